#pragma once
/// \file params.h
/// \brief Typed parameter values of node instances, and their canonical text for cache keys.

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace soma::graph {

enum class ParamKind { Bool, Int, Float, String, Enum, FloatList, Path };
/// \brief The kind's name in docs and messages.
/// \param kind any kind
const char* paramKindName(ParamKind kind);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

/// \brief Exact, type-tagged text for cache keys: the same value always gives the same text,
/// different values never do.
/// \param value any parameter value
std::string canonicalText(const ParamValue& value);
/// \brief Human-readable form for docs and messages (shortest round-trip for numbers).
/// \param value any parameter value
std::string displayText(const ParamValue& value);

/// The resolved parameters of one node instance (every declared parameter is present).
class Params {
public:
    /// \brief Sets (or replaces) parameter `name`.
    /// \param name  the parameter's name
    /// \param value its value
    void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }
    /// \brief True when parameter `name` is set.
    /// \param name the parameter's name
    bool has(const std::string& name) const { return values_.count(name) != 0; }
    /// \brief The value of parameter `name`.
    /// \param name the parameter's name
    /// \throw std::out_of_range when there is none
    const ParamValue& get(const std::string& name) const;

    // The typed getters below throw std::out_of_range for a missing parameter and
    // std::bad_variant_access when it holds another type.

    bool boolean(const std::string& name) const { return std::get<bool>(get(name)); }
    std::int64_t integer(const std::string& name) const { return std::get<std::int64_t>(get(name)); }
    double number(const std::string& name) const { return std::get<double>(get(name)); }
    const std::string& text(const std::string& name) const { return std::get<std::string>(get(name)); }
    /// \brief A text parameter read as a comma-separated list ("a, b,,c" -> a, b, c): items
    /// trimmed of spaces, empty ones left out.
    std::vector<std::string> list(const std::string& name) const;
    const std::vector<double>& numbers(const std::string& name) const {
        return std::get<std::vector<double>>(get(name));
    }
    const std::map<std::string, ParamValue>& all() const { return values_; }

private:
    std::map<std::string, ParamValue> values_;
};

} // namespace soma::graph
