#pragma once
/// \file value.h
/// \brief Values that travel on ports, and the registry of their types.
///
/// The engine knows values only through this interface: a stable type name, a content hash,
/// a byte size (for the memory cache budget) and a disk form (for the disk cache and for the
/// readable copies in results/). Concrete types (Mesh, Grid, Table...) live in nodes/.

#include "graph/hash.h"

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace soma::graph {

class Value {
public:
    virtual ~Value() = default;
    /// \brief The registered ValueType name of this value.
    virtual const std::string& typeName() const = 0;
    /// \brief A hash of the value's content (equal values, equal hashes).
    virtual Hash128 contentHash() const = 0;
    /// \brief Approximate bytes held in memory, for the MemoryCache's budget.
    virtual std::size_t byteSize() const = 0;
    /// One line for logs and `soma graph`, e.g. "12,480 vertices, 24,956 triangles".
    virtual std::string summary() const { return {}; }
    /// What a person reads at the end of `soma run`: the named fields of the value (a one-row
    /// table's cells, one per line, with units), or "" for a value that is not read on a terminal.
    /// \param fields the field names (PortDecl::summary); unknown ones are left out
    virtual std::string report(const std::vector<std::string>& fields) const { return {}; }
};

using ValuePtr = std::shared_ptr<const Value>;

/// \brief A Value whose typeName() is its class's kTypeName (the name its ValueType registers).
/// \tparam Derived the concrete class (CRTP), with a static kTypeName
template <typename Derived>
class NamedValue : public Value {
public:
    const std::string& typeName() const override {
        static const std::string name = Derived::kTypeName;
        return name;
    }
};

/// Thrown by a ValueType's load when a file on disk is not a valid value of that type.
class ValueLoadError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ValueType {
    std::string name;
    std::string doc;
    /// Writes `value` as files named `<stem><extension>` inside `dir`; returns the file names.
    std::function<std::vector<std::string>(const Value&, const std::filesystem::path& dir, const std::string& stem)>
        save;
    /// Reads back what save wrote; throws ValueLoadError on damaged or foreign files.
    std::function<ValuePtr(const std::filesystem::path& dir, const std::string& stem)> load;
};

/// \brief The ValueType of T, named T::kTypeName, whose save is handed the T itself.
/// \tparam T a Value subclass with a static kTypeName
/// \param doc the type's one-line description
/// \param save writes a `const T&` into a folder under a stem; returns the file names
/// \param load as ValueType::load
template <typename T, typename Save>
ValueType makeValueType(std::string doc, Save save, decltype(ValueType::load) load) {
    ValueType type;
    type.name = T::kTypeName;
    type.doc = std::move(doc);
    type.save = [save](const Value& value, const std::filesystem::path& dir, const std::string& stem) {
        return save(static_cast<const T&>(value), dir, stem);
    };
    type.load = std::move(load);
    return type;
}

/// \brief One file of a value's disk form: its ending (with the dot) and what writes it.
template <typename T>
using ValueFile = std::pair<std::string, std::function<void(const T&, const std::filesystem::path&)>>;

/// \brief The ValueType of a T kept as files `<stem><ending>`, written in the order given and read
/// back from one of them.
/// \tparam T a Value subclass with a static kTypeName
/// \param doc the type's one-line description
/// \param files each file's ending and writer; save returns their names in this order
/// \param readExtension the ending of the file load reads
/// \param read reads a file path back into a value (a shared_ptr to T or a ValuePtr)
template <typename T, typename Read>
ValueType filesValueType(std::string doc, std::vector<ValueFile<T>> files, std::string readExtension, Read read) {
    return makeValueType<T>(
        std::move(doc),
        [files](const T& value, const std::filesystem::path& dir, const std::string& stem) {
        std::vector<std::string> names;
        for (const auto& [extension, write] : files) {
            names.push_back(stem + extension);
            write(value, dir / names.back());
        }
        return names;
        },
        [readExtension, read](const std::filesystem::path& dir, const std::string& stem) -> ValuePtr {
            return read(dir / (stem + readExtension));
        });
}

/// \brief The ValueType of a T kept as one file, `<stem><extension>`: filesValueType with one file.
template <typename T, typename Write, typename Read>
ValueType oneFileValueType(std::string doc, const std::string& extension, Write write, Read read) {
    return filesValueType<T>(std::move(doc), {{extension, write}}, extension, read);
}

class ValueTypeRegistry {
public:
    /// \brief Registers a value type.
    /// \param type a named type with save and load
    /// \throw std::logic_error without save or load, or for a name registered twice
    void add(ValueType type);
    /// \brief The type named `name`, or nullptr.
    /// \param name a ValueType name
    const ValueType* find(const std::string& name) const;
    /// \brief Every registered name, sorted.
    std::vector<std::string> names() const;

private:
    std::map<std::string, ValueType> types_;
};

/// \brief Checked downcast of a port value, with an error naming both types.
/// \tparam T a Value subclass with a static kTypeName
/// \param value the port's value (may be null)
/// \throw std::logic_error when value is null or not a T
template <typename T>
std::shared_ptr<const T> valueAs(const ValuePtr& value) {
    auto typed = std::dynamic_pointer_cast<const T>(value);
    if (!typed)
        throw std::logic_error("port value of type '" + (value ? value->typeName() : std::string("null")) +
                               "' is not a " + T::kTypeName);
    return typed;
}

} // namespace soma::graph
