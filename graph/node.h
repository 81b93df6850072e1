#pragma once
/// \file node.h
/// \brief Node types: declared once (ports, parameters, version, interface) with a builder in
/// the manner of Blender's node_declare(), computed by a function that sees only its context.

#include "graph/params.h"
#include "graph/value.h"

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace soma::graph {

struct PortDecl {
    std::string name;
    std::string type; ///< a ValueType name
    std::string doc;
    bool optional = false;
    /// The fields of this output that `soma run` prints at the end (a summary table's key cells).
    std::vector<std::string> summary;
};

struct ParamDecl {
    std::string name;
    ParamKind kind = ParamKind::Float;
    std::optional<ParamValue> defaultValue; ///< absent: the parameter is required
    std::optional<double> min, max;         ///< inclusive; numbers and float-list elements
    std::vector<std::string> choices;       ///< Enum only
    std::string unit;                       ///< "m", "voxels", "" for none
    std::string doc;
};

class ComputeContext;
using ComputeFn = std::function<void(ComputeContext&)>;

struct NodeType {
    std::string name; ///< "family.kind", e.g. "vdb.filter"
    std::string doc;
    std::string interface; ///< types with the same interface have the same ports and swap freely
    int version = 1;       ///< bump whenever results change
    std::vector<PortDecl> inputs, outputs;
    std::vector<ParamDecl> params;
    ComputeFn compute;

    /// \brief The part of the name before the first '.' ("vdb" for "vdb.filter").
    std::string family() const { return name.substr(0, name.find('.')); }
    /// \brief The input port declared as `port`, or nullptr.
    /// \param port a port name
    const PortDecl* input(const std::string& port) const;
    /// \brief The output port declared as `port`, or nullptr.
    /// \param port a port name
    const PortDecl* output(const std::string& port) const;
    /// \brief The parameter declared as `param`, or nullptr.
    /// \param param a parameter name
    const ParamDecl* param(const std::string& param) const;
    /// A sink (no outputs) runs for its side effect when named in `outputs` and is never cached.
    bool isSink() const { return outputs.empty(); }
};

/// Thrown by compute functions for bad data (a clear message; the engine adds the node id).
class NodeError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// \brief Calls `fn`, rethrowing an `Error` it throws (a library's report of bad input) as a
/// NodeError with the same message.
/// \tparam Error the exception type to rethrow (derived types included)
/// \param fn     the call
/// \return what `fn` returns
template <typename Error, typename Fn>
auto asNodeError(Fn&& fn) -> decltype(fn()) {
    try {
        return fn();
    } catch (const Error& e) {
        throw NodeError(e.what());
    }
}

/// What a compute function sees: its resolved parameters, its inputs, its outputs.
class ComputeContext {
public:
    /// \param type     the node's type (kept by reference)
    /// \param nodeId   the instance's id in the pipeline
    /// \param cacheKey hex key of the node's results
    /// \param params   the resolved parameters (kept by reference)
    /// \param inputs   input port -> value, for the connected ports
    /// \param baseDir  the folder relative path parameters resolve against
    /// \param progress receives (fraction in [0, 1], note); empty: progress is not reported
    /// \param warn     receives warnings; empty: they are dropped
    /// \param cancel   set to true to ask the node to stop; null: never cancelled
    ComputeContext(const NodeType& type, std::string nodeId, std::string cacheKey, const Params& params,
                   std::map<std::string, ValuePtr> inputs, std::filesystem::path baseDir,
                   std::function<void(double, const std::string&)> progress,
                   std::function<void(const std::string&)> warn, const std::atomic<bool>* cancel);

    /// \brief The instance's id in the pipeline.
    const std::string& nodeId() const { return nodeId_; }
    /// \brief The node's type.
    const NodeType& type() const { return type_; }
    const std::string& cacheKey() const { return cacheKey_; } ///< hex key of this node's results
    /// "name=value ..." of every resolved parameter, for provenance metadata.
    std::string paramsText() const;
    const Params& params() const { return params_; }
    /// \brief Resolves a path parameter against the pipeline file's folder (absolute paths stay).
    /// \param param the name of a Path (or String) parameter
    /// \throw std::out_of_range when there is no such parameter
    std::filesystem::path path(const std::string& param) const;

    /// \brief True when input `port` is connected (an optional input may not be).
    /// \param port an input port name
    bool hasInput(const std::string& port) const { return inputs_.count(port) != 0; }
    /// \brief The value on input `port`.
    /// \param port an input port name
    /// \throw NodeError when the port is not connected
    const ValuePtr& input(const std::string& port) const;
    /// \brief The value on input `port` as a T.
    /// \param port an input port name
    /// \throw NodeError when the port is not connected
    /// \throw std::logic_error when the value is not a T (valueAs)
    template <typename T>
    std::shared_ptr<const T> input(const std::string& port) const {
        return valueAs<T>(input(port));
    }
    /// \brief Sets output `port`; a second call replaces the first.
    /// \param port  a declared output port
    /// \param value a value of the port's declared type
    /// \throw std::logic_error for an undeclared port, a null value or a value of another type
    void setOutput(const std::string& port, ValuePtr value);
    /// \brief The outputs set so far.
    const std::map<std::string, ValuePtr>& outputs() const { return outputs_; }

    /// \brief Reports progress; also the point where a long compute notices cancellation.
    /// \param fraction of the node's work done, clamped to [0, 1]
    /// \param what     a short note on the stage; empty: none
    /// \throw NodeError("cancelled") once cancellation is requested
    void progress(double fraction, const std::string& what = {}) const;
    /// \brief True once cancellation is requested.
    bool cancelled() const { return cancel_ && cancel_->load(); }
    /// \brief A problem worth telling the user that does not stop the node (shown as a warning).
    /// \param message the warning's text
    void warn(const std::string& message) const {
        if (warn_) warn_(message);
    }

private:
    const NodeType& type_;
    std::string nodeId_;
    std::string cacheKey_;
    const Params& params_;
    std::map<std::string, ValuePtr> inputs_;
    std::map<std::string, ValuePtr> outputs_;
    std::filesystem::path baseDir_;
    std::function<void(double, const std::string&)> progress_;
    std::function<void(const std::string&)> warn_;
    const std::atomic<bool>* cancel_;
};

/// Declares one parameter; returned by NodeBuilder's param functions for chaining.
class ParamBuilder {
public:
    /// \param type  the node type being declared
    /// \param index the parameter's index in type.params
    ParamBuilder(NodeType& type, std::size_t index) : type_(&type), index_(index) {}
    /// \brief Inclusive bounds on the value (numbers, and each element of a float list).
    /// \param min the lowest allowed value, in the parameter's unit
    /// \param max the highest allowed value, in the parameter's unit
    ParamBuilder& range(double min, double max);
    /// \brief An inclusive lower bound only.
    /// \param min the lowest allowed value, in the parameter's unit
    ParamBuilder& min(double min);
    /// \brief The unit shown in docs ("m", "voxels", "radians").
    /// \param unit the unit's short name; "" for none
    ParamBuilder& unit(std::string unit);
    /// \brief The parameter's doc (required: NodeRegistry::add refuses a parameter without one).
    /// \param doc one or two sentences
    ParamBuilder& doc(std::string doc);

private:
    ParamDecl& decl() { return type_->params[index_]; }
    NodeType* type_;
    std::size_t index_;
};

class PortBuilder {
public:
    /// \param ports the type's inputs or outputs
    /// \param index the port's index in `ports`
    PortBuilder(std::vector<PortDecl>& ports, std::size_t index) : ports_(&ports), index_(index) {}
    /// \brief The port's doc.
    /// \param doc one sentence
    PortBuilder& doc(std::string doc);
    /// \brief Marks an input that may be left unconnected (see ComputeContext::hasInput).
    PortBuilder& optional();
    /// \brief The fields `soma run` prints when it made this output (the values a user ran it
    /// for).
    /// \param fields field names as the value's report() knows them
    PortBuilder& summary(std::vector<std::string> fields);

private:
    std::vector<PortDecl>* ports_;
    std::size_t index_;
};

class NodeBuilder {
public:
    /// \param type the node type to fill in (its name is already set)
    explicit NodeBuilder(NodeType& type) : type_(type) {}
    /// \brief The type's doc (required).
    /// \param doc what the node computes
    NodeBuilder& doc(std::string doc);
    /// \brief The type's version, part of every cache key: bump it whenever results change.
    /// \param version 1 for a new type
    NodeBuilder& version(int version);
    /// \brief The interface this type shares with others that swap for it.
    /// \param name the interface's name; "" for none
    NodeBuilder& interface(std::string name);
    /// \brief Declares an input port.
    /// \param name      the port's name
    /// \param valueType a ValueType name
    PortBuilder input(std::string name, std::string valueType);
    /// \brief Declares an output port.
    /// \param name      the port's name
    /// \param valueType a ValueType name
    PortBuilder output(std::string name, std::string valueType);
    /// \brief Declares a Bool parameter.
    /// \param name         the parameter's name
    /// \param defaultValue its value when the pipeline gives none
    ParamBuilder boolean(std::string name, bool defaultValue);
    /// \brief Declares an Int parameter.
    /// \param name         the parameter's name
    /// \param defaultValue its value when the pipeline gives none
    ParamBuilder integer(std::string name, std::int64_t defaultValue);
    /// \brief Declares a Float parameter.
    /// \param name         the parameter's name
    /// \param defaultValue its value when the pipeline gives none, in the parameter's unit
    ParamBuilder number(std::string name, double defaultValue);
    /// \brief Declares a FloatList parameter.
    /// \param name         the parameter's name
    /// \param defaultValue its value when the pipeline gives none (may be empty)
    ParamBuilder numbers(std::string name, std::vector<double> defaultValue);
    /// \brief Declares a String parameter.
    /// \param name         the parameter's name
    /// \param defaultValue its value when the pipeline gives none
    ParamBuilder text(std::string name, std::string defaultValue);
    /// \brief Declares an Enum parameter.
    /// \param name         the parameter's name
    /// \param defaultValue its value when the pipeline gives none; must be one of `choices`
    ///                     (NodeRegistry::add checks)
    /// \param choices      the allowed values
    ParamBuilder choice(std::string name, std::string defaultValue, std::vector<std::string> choices);
    /// \brief A file the node reads: its content, not its name, enters the cache key. Required
    /// (no default).
    /// \param name the parameter's name
    ParamBuilder path(std::string name);
    /// \brief The compute function (required).
    /// \param fn called with the node's context; throws (NodeError for bad data) to fail the node
    NodeBuilder& compute(ComputeFn fn);

private:
    ParamBuilder add(std::string name, ParamKind kind, std::optional<ParamValue> value);
    NodeType& type_;
};

class NodeRegistry {
public:
    using Declare = std::function<void(NodeBuilder&)>;
    /// \brief Declares a node type.
    /// \param name    "family.kind"
    /// \param declare fills the type in through a NodeBuilder
    /// \throw std::logic_error on a duplicate name or a bad declaration (a name without '.', no
    ///        compute function, no doc, a parameter without doc, an Enum default not among its
    ///        choices)
    void add(const std::string& name, const Declare& declare);
    /// \brief The type named `name`, or nullptr.
    /// \param name "family.kind"
    const NodeType* find(const std::string& name) const;
    /// \brief Every registered type, by name.
    std::vector<const NodeType*> all() const;
    /// \brief The registered name closest to `name` (edit distance), or "" when none is close.
    /// \param name a misspelt type name
    std::string nearest(const std::string& name) const;

private:
    std::map<std::string, std::unique_ptr<NodeType>> types_;
};

/// \brief Optimal string alignment distance (Levenshtein plus adjacent transpositions); used for
/// "did you mean" suggestions.
/// \param a one string
/// \param b the other
std::size_t editDistance(const std::string& a, const std::string& b);
/// \brief The candidate closest to `name` by editDistance, or "" when none is close.
/// \param name       a misspelt name
/// \param candidates the names that exist
std::string nearestName(const std::string& name, const std::vector<std::string>& candidates);

} // namespace soma::graph
