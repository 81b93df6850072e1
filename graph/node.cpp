#include "graph/node.h"

#include <algorithm>
#include <stdexcept>

namespace soma::graph {

namespace {

template <typename Decl>
const Decl* findByName(const std::vector<Decl>& decls, const std::string& name) {
    auto it = std::find_if(decls.begin(), decls.end(), [&](const Decl& d) { return d.name == name; });
    return it == decls.end() ? nullptr : &*it;
}

} // namespace

const PortDecl* NodeType::input(const std::string& port) const { return findByName(inputs, port); }
const PortDecl* NodeType::output(const std::string& port) const { return findByName(outputs, port); }
const ParamDecl* NodeType::param(const std::string& name) const { return findByName(params, name); }

ComputeContext::ComputeContext(const NodeType& type, std::string nodeId, std::string cacheKey, const Params& params,
                               std::map<std::string, ValuePtr> inputs, std::filesystem::path baseDir,
                               std::function<void(double, const std::string&)> progress,
                               std::function<void(const std::string&)> warn, const std::atomic<bool>* cancel)
    : type_(type), nodeId_(std::move(nodeId)), cacheKey_(std::move(cacheKey)), params_(params),
      inputs_(std::move(inputs)), baseDir_(std::move(baseDir)), progress_(std::move(progress)), warn_(std::move(warn)),
      cancel_(cancel) {}

std::string ComputeContext::paramsText() const {
    std::string text;
    for (const auto& [name, value] : params_.all()) text += (text.empty() ? "" : " ") + name + "=" + displayText(value);
    return text;
}

std::filesystem::path ComputeContext::path(const std::string& param) const {
    std::filesystem::path p = params_.text(param);
    return p.is_absolute() ? p : baseDir_ / p;
}

const ValuePtr& ComputeContext::input(const std::string& port) const {
    auto it = inputs_.find(port);
    if (it == inputs_.end()) throw NodeError("input '" + port + "' is not connected");
    return it->second;
}

void ComputeContext::setOutput(const std::string& port, ValuePtr value) {
    const PortDecl* decl = type_.output(port);
    if (!decl) throw std::logic_error(type_.name + " has no output port '" + port + "'");
    if (!value || value->typeName() != decl->type)
        throw std::logic_error(type_.name + "." + port + " must be a " + decl->type + ", got " +
                               (value ? value->typeName() : std::string("null")));
    outputs_[port] = std::move(value);
}

void ComputeContext::progress(double fraction, const std::string& what) const {
    if (cancelled()) throw NodeError("cancelled");
    if (progress_) progress_(std::clamp(fraction, 0.0, 1.0), what);
}

ParamBuilder& ParamBuilder::range(double lo, double hi) {
    decl().min = lo;
    decl().max = hi;
    return *this;
}
ParamBuilder& ParamBuilder::min(double lo) {
    decl().min = lo;
    return *this;
}
ParamBuilder& ParamBuilder::unit(std::string unit) {
    decl().unit = std::move(unit);
    return *this;
}
ParamBuilder& ParamBuilder::doc(std::string doc) {
    decl().doc = std::move(doc);
    return *this;
}

PortBuilder& PortBuilder::doc(std::string doc) {
    (*ports_)[index_].doc = std::move(doc);
    return *this;
}
PortBuilder& PortBuilder::optional() {
    (*ports_)[index_].optional = true;
    return *this;
}

PortBuilder& PortBuilder::summary(std::vector<std::string> fields) {
    (*ports_)[index_].summary = std::move(fields);
    return *this;
}

NodeBuilder& NodeBuilder::doc(std::string doc) {
    type_.doc = std::move(doc);
    return *this;
}
NodeBuilder& NodeBuilder::version(int version) {
    type_.version = version;
    return *this;
}
NodeBuilder& NodeBuilder::interface(std::string name) {
    type_.interface = std::move(name);
    return *this;
}
PortBuilder NodeBuilder::input(std::string name, std::string valueType) {
    type_.inputs.push_back({std::move(name), std::move(valueType), {}, false, {}});
    return PortBuilder(type_.inputs, type_.inputs.size() - 1);
}
PortBuilder NodeBuilder::output(std::string name, std::string valueType) {
    type_.outputs.push_back({std::move(name), std::move(valueType), {}, false, {}});
    return PortBuilder(type_.outputs, type_.outputs.size() - 1);
}
ParamBuilder NodeBuilder::add(std::string name, ParamKind kind, std::optional<ParamValue> value) {
    ParamDecl decl;
    decl.name = std::move(name);
    decl.kind = kind;
    decl.defaultValue = std::move(value);
    type_.params.push_back(std::move(decl));
    return ParamBuilder(type_, type_.params.size() - 1);
}
ParamBuilder NodeBuilder::boolean(std::string name, bool value) { return add(std::move(name), ParamKind::Bool, value); }
ParamBuilder NodeBuilder::integer(std::string name, std::int64_t value) {
    return add(std::move(name), ParamKind::Int, value);
}
ParamBuilder NodeBuilder::number(std::string name, double value) {
    return add(std::move(name), ParamKind::Float, value);
}
ParamBuilder NodeBuilder::numbers(std::string name, std::vector<double> value) {
    return add(std::move(name), ParamKind::FloatList, std::move(value));
}
ParamBuilder NodeBuilder::text(std::string name, std::string value) {
    return add(std::move(name), ParamKind::String, std::move(value));
}
ParamBuilder NodeBuilder::choice(std::string name, std::string value, std::vector<std::string> choices) {
    ParamBuilder builder = add(std::move(name), ParamKind::Enum, std::move(value));
    type_.params.back().choices = std::move(choices);
    return builder;
}
ParamBuilder NodeBuilder::path(std::string name) { return add(std::move(name), ParamKind::Path, std::nullopt); }
NodeBuilder& NodeBuilder::compute(ComputeFn fn) {
    type_.compute = std::move(fn);
    return *this;
}

namespace {

void checkDeclaration(const NodeType& type) {
    auto fail = [&](const std::string& what) { throw std::logic_error("node type " + type.name + ": " + what); };
    if (type.name.find('.') == std::string::npos) fail("name must be family.kind");
    if (!type.compute) fail("no compute function");
    if (type.doc.empty()) fail("no doc");
    for (const ParamDecl& p : type.params) {
        if (p.doc.empty()) fail("parameter '" + p.name + "' has no doc");
        if (p.kind == ParamKind::Enum && p.defaultValue &&
            std::find(p.choices.begin(), p.choices.end(), std::get<std::string>(*p.defaultValue)) == p.choices.end())
            fail("default of '" + p.name + "' is not one of its choices");
    }
}

} // namespace

void NodeRegistry::add(const std::string& name, const Declare& declare) {
    if (types_.count(name)) throw std::logic_error("node type " + name + " declared twice");
    auto type = std::make_unique<NodeType>();
    type->name = name;
    NodeBuilder builder(*type);
    declare(builder);
    checkDeclaration(*type);
    types_[name] = std::move(type);
}

const NodeType* NodeRegistry::find(const std::string& name) const {
    auto it = types_.find(name);
    return it == types_.end() ? nullptr : it->second.get();
}

std::vector<const NodeType*> NodeRegistry::all() const {
    std::vector<const NodeType*> list;
    for (const auto& [name, type] : types_) list.push_back(type.get());
    return list;
}

std::string NodeRegistry::nearest(const std::string& name) const {
    std::vector<std::string> names;
    for (const auto& [n, type] : types_) names.push_back(n);
    return nearestName(name, names);
}

// Optimal string alignment distance: Levenshtein plus adjacent transpositions, the most
// common typo ("valeu" for "value").
std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
        for (std::size_t j = 1; j <= b.size(); ++j) {
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[a.size()][b.size()];
}

std::string nearestName(const std::string& name, const std::vector<std::string>& candidates) {
    // Close means a third of the name at most, and never the whole of it ('c' is not a typo of 'a').
    std::size_t limit = std::max<std::size_t>(1, name.size() / 3), bestDistance = limit + 1;
    std::string best;
    for (const std::string& candidate : candidates) {
        std::size_t d = editDistance(name, candidate);
        if (d < bestDistance && d < name.size()) {
            bestDistance = d;
            best = candidate;
        }
    }
    return best;
}

} // namespace soma::graph
