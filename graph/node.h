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
    std::string name;      ///< "family.kind", e.g. "vdb.filter"
    std::string doc;
    std::string interface; ///< types with the same interface have the same ports and swap freely
    int version = 1;       ///< bump whenever results change
    std::vector<PortDecl> inputs, outputs;
    std::vector<ParamDecl> params;
    ComputeFn compute;

    std::string family() const { return name.substr(0, name.find('.')); }
    const PortDecl* input(const std::string& port) const;
    const PortDecl* output(const std::string& port) const;
    const ParamDecl* param(const std::string& param) const;
    /// A sink (no outputs) runs for its side effect when named in `outputs` and is never cached.
    bool isSink() const { return outputs.empty(); }
};

/// Thrown by compute functions for bad data (a clear message; the engine adds the node id).
class NodeError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// What a compute function sees: its resolved parameters, its inputs, its outputs.
class ComputeContext {
public:
    ComputeContext(const NodeType& type, std::string nodeId, std::string cacheKey, const Params& params,
                   std::map<std::string, ValuePtr> inputs, std::filesystem::path baseDir,
                   std::function<void(double, const std::string&)> progress,
                   std::function<void(const std::string&)> warn, const std::atomic<bool>* cancel);

    const std::string& nodeId() const { return nodeId_; }
    const NodeType& type() const { return type_; }
    const std::string& cacheKey() const { return cacheKey_; } ///< hex key of this node's results
    /// "name=value ..." of every resolved parameter, for provenance metadata.
    std::string paramsText() const;
    const Params& params() const { return params_; }
    /// Resolves a path parameter against the pipeline file's folder.
    std::filesystem::path path(const std::string& param) const;

    bool hasInput(const std::string& port) const { return inputs_.count(port) != 0; }
    const ValuePtr& input(const std::string& port) const;
    template <typename T>
    std::shared_ptr<const T> input(const std::string& port) const { return valueAs<T>(input(port)); }
    void setOutput(const std::string& port, ValuePtr value);
    const std::map<std::string, ValuePtr>& outputs() const { return outputs_; }

    /// Reports progress in [0, 1]; throws NodeError("cancelled") once cancellation is requested.
    void progress(double fraction, const std::string& what = {}) const;
    bool cancelled() const { return cancel_ && cancel_->load(); }
    /// A problem worth telling the user that does not stop the node (shown as a warning).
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
    ParamBuilder(NodeType& type, std::size_t index) : type_(&type), index_(index) {}
    ParamBuilder& range(double min, double max);
    ParamBuilder& min(double min);
    ParamBuilder& unit(std::string unit);
    ParamBuilder& doc(std::string doc);

private:
    ParamDecl& decl() { return type_->params[index_]; }
    NodeType* type_;
    std::size_t index_;
};

class PortBuilder {
public:
    PortBuilder(std::vector<PortDecl>& ports, std::size_t index) : ports_(&ports), index_(index) {}
    PortBuilder& doc(std::string doc);
    PortBuilder& optional();
    /// The fields `soma run` prints when it made this output (the values a user ran it for).
    PortBuilder& summary(std::vector<std::string> fields);

private:
    std::vector<PortDecl>* ports_;
    std::size_t index_;
};

class NodeBuilder {
public:
    explicit NodeBuilder(NodeType& type) : type_(type) {}
    NodeBuilder& doc(std::string doc);
    NodeBuilder& version(int version);
    NodeBuilder& interface(std::string name);
    PortBuilder input(std::string name, std::string valueType);
    PortBuilder output(std::string name, std::string valueType);
    ParamBuilder boolean(std::string name, bool defaultValue);
    ParamBuilder integer(std::string name, std::int64_t defaultValue);
    ParamBuilder number(std::string name, double defaultValue);
    ParamBuilder numbers(std::string name, std::vector<double> defaultValue);
    ParamBuilder text(std::string name, std::string defaultValue);
    ParamBuilder choice(std::string name, std::string defaultValue, std::vector<std::string> choices);
    /// A file the node reads: its content, not its name, enters the cache key.
    ParamBuilder path(std::string name);
    NodeBuilder& compute(ComputeFn fn);

private:
    ParamBuilder add(std::string name, ParamKind kind, std::optional<ParamValue> value);
    NodeType& type_;
};

class NodeRegistry {
public:
    using Declare = std::function<void(NodeBuilder&)>;
    /// Declares a node type; throws std::logic_error on a duplicate name or a bad declaration.
    void add(const std::string& name, const Declare& declare);
    const NodeType* find(const std::string& name) const;
    std::vector<const NodeType*> all() const;
    /// The registered name closest to `name` (edit distance), or "" when none is close.
    std::string nearest(const std::string& name) const;

private:
    std::map<std::string, std::unique_ptr<NodeType>> types_;
};

/// Levenshtein distance; used for "did you mean" suggestions.
std::size_t editDistance(const std::string& a, const std::string& b);
std::string nearestName(const std::string& name, const std::vector<std::string>& candidates);

} // namespace soma::graph
