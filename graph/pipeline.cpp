#include "graph/pipeline.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#ifndef SOMA_PIPELINE_DIR
#define SOMA_PIPELINE_DIR "pipelines"
#endif

namespace soma::graph {

std::filesystem::path shippedPipeline(const std::string& file) {
    std::filesystem::path local = std::filesystem::path("pipelines") / file;
    return std::filesystem::exists(local) ? local : std::filesystem::path(SOMA_PIPELINE_DIR) / file;
}

std::string SourceLoc::str() const {
    if (line == 0) return "command line: " + file;
    return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

namespace {

/// A pipeline-parameter reference, ${name}, inside a scalar.
const std::regex kReference(R"(\$\{([^}]*)\})");

std::string joinDiagnostics(const std::vector<Diagnostic>& diagnostics) {
    std::string text;
    for (const Diagnostic& d : diagnostics) text += (text.empty() ? "" : "\n") + d.str();
    return text;
}

std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates) {
    std::string near = nearestName(name, candidates);
    return near.empty() ? "" : " (did you mean '" + near + "'?)";
}

std::string join(const std::vector<std::string>& items, const char* separator) {
    std::string text;
    for (const std::string& item : items) text += (text.empty() ? "" : separator) + item;
    return text;
}

template <typename Decls>
std::vector<std::string> namesOf(const Decls& decls) {
    std::vector<std::string> names;
    for (const auto& d : decls) names.push_back(d.name);
    return names;
}

bool isIdentifier(const std::string& text) {
    static const std::regex pattern("[A-Za-z_][A-Za-z0-9_-]*");
    return std::regex_match(text, pattern);
}

bool parseDouble(const std::string& text, double& value) {
    if (text.empty()) return false;
    errno = 0;
    char* end = nullptr;
    value = std::strtod(text.c_str(), &end);
    return end == text.c_str() + text.size() && errno == 0 && std::isfinite(value);
}

bool parseInteger(const std::string& text, std::int64_t& value) {
    const char* begin = text.c_str() + (text.size() > 1 && text[0] == '+');
    const char* end = text.c_str() + text.size();
    auto result = std::from_chars(begin, end, value);
    return !text.empty() && result.ec == std::errc() && result.ptr == end;
}

/// Loads and checks one pipeline; collects every problem instead of stopping at the first.
class Loader {
public:
    Loader(std::string fileName, const NodeRegistry& nodes, const std::vector<Override>& overrides)
        : file_(std::move(fileName)), nodeTypes_(nodes), overrides_(overrides) {}

    Pipeline load(const std::string& text, const std::filesystem::path& baseDir) {
        Pipeline pipeline;
        pipeline.file = file_;
        pipeline.baseDir = baseDir;
        YAML::Node root;
        try {
            root = YAML::Load(text);
        } catch (const YAML::Exception& e) {
            error(locOf(e.mark), "invalid YAML: " + e.msg);
            throw PipelineError(diagnostics_);
        }
        if (!root.IsMap()) {
            error(locOf(root.Mark()), "a pipeline is a map with keys pipeline, params, nodes, outputs");
            throw PipelineError(diagnostics_);
        }
        readTopLevel(root, pipeline);
        applyOverrides();
        readPipelineParams(pipeline);
        readNodes(pipeline);
        resolveInputs(pipeline);
        readOutputs(pipeline);
        if (diagnostics_.empty()) sortTopologically(pipeline);
        if (!diagnostics_.empty()) throw PipelineError(diagnostics_);
        return pipeline;
    }

private:
    struct RawNode {
        std::string id;
        YAML::Node body;
        SourceLoc where;
    };

    SourceLoc locOf(const YAML::Mark& mark) const {
        if (mark.line < 0) return {file_, 1, 1};
        return {file_, mark.line + 1, mark.column + 1};
    }
    void error(const SourceLoc& where, std::string message) { diagnostics_.push_back({where, std::move(message)}); }

    // Where a value came from: the YAML text, or the --set that replaced it.
    SourceLoc locOfValue(const std::string& overrideKey, const YAML::Node& node) const {
        auto it = overrideLocs_.find(overrideKey);
        return it != overrideLocs_.end() ? it->second : locOf(node.Mark());
    }

    void readTopLevel(const YAML::Node& root, Pipeline& pipeline) {
        static const std::vector<std::string> keys = {"pipeline", "params", "nodes", "outputs"};
        std::set<std::string> seen;
        for (auto it = root.begin(); it != root.end(); ++it) {
            std::string key = it->first.Scalar();
            SourceLoc where = locOf(it->first.Mark());
            if (!seen.insert(key).second) error(where, "duplicate top-level key '" + key + "'");
            if (std::find(keys.begin(), keys.end(), key) == keys.end())
                error(where,
                      "unknown top-level key '" + key + "'" + didYouMean(key, keys) + "; expected " + join(keys, ", "));
        }
        if (!root["pipeline"] || !root["pipeline"].IsScalar() || !isIdentifier(root["pipeline"].Scalar()))
            error(locOf(root["pipeline"] ? root["pipeline"].Mark() : root.Mark()),
                  "'pipeline' must name the pipeline (letters, digits, '_' or '-')");
        else
            pipeline.name = root["pipeline"].Scalar();
        params_ = root["params"] ? root["params"] : YAML::Node(YAML::NodeType::Map);
        if (!params_.IsMap()) error(locOf(params_.Mark()), "'params' must be a map of name: value");
        // A missing key gives an invalid node, and assigning one throws yaml-cpp's "invalid node":
        // absence is an undefined node here, which tests false.
        auto child = [&](const char* key) { return root[key] ? root[key] : YAML::Node(YAML::NodeType::Undefined); };
        nodes_ = child("nodes");
        if (!nodes_ || !nodes_.IsMap() || nodes_.size() == 0)
            error(locOf(nodes_ ? nodes_.Mark() : root.Mark()),
                  "'nodes' must be a non-empty map of id: {type, in, params}");
        outputs_ = child("outputs");
        if (!outputs_ || !outputs_.IsSequence() || outputs_.size() == 0)
            error(locOf(outputs_ ? outputs_.Mark() : root.Mark()),
                  "'outputs' must be a non-empty list of node.port (or a sink node's id)");
    }

    // A default YAML::Node is a defined null, so absence needs optional.
    std::optional<YAML::Node> findNode(const std::string& id) const {
        if (!nodes_ || !nodes_.IsMap()) return std::nullopt;
        for (auto it = nodes_.begin(); it != nodes_.end(); ++it)
            if (it->first.Scalar() == id) return it->second;
        return std::nullopt;
    }

    std::vector<std::string> nodeIds() const {
        std::vector<std::string> ids;
        if (nodes_ && nodes_.IsMap())
            for (auto it = nodes_.begin(); it != nodes_.end(); ++it) ids.push_back(it->first.Scalar());
        return ids;
    }

    void applyOverrides() {
        for (const Override& o : overrides_) {
            SourceLoc where{o.str(), 0, 0};
            YAML::Node value;
            try {
                value = YAML::Load(o.value);
            } catch (const YAML::Exception& e) {
                error(where, "value is not valid YAML: " + e.msg);
                continue;
            }
            std::size_t dot = o.key.find('.');
            if (dot == std::string::npos) {
                if (!params_.IsMap() || !params_[o.key]) {
                    std::vector<std::string> names;
                    if (params_.IsMap())
                        for (auto it = params_.begin(); it != params_.end(); ++it) names.push_back(it->first.Scalar());
                    error(where, "the pipeline has no parameter '" + o.key + "'" + didYouMean(o.key, names));
                    continue;
                }
                params_[o.key] = value;
                overrideLocs_["params/" + o.key] = where;
                continue;
            }
            std::string id = o.key.substr(0, dot), field = o.key.substr(dot + 1);
            std::optional<YAML::Node> found = findNode(id);
            if (!found || !found->IsMap()) {
                error(where, "no node '" + id + "'" + didYouMean(id, nodeIds()));
                continue;
            }
            YAML::Node node = *found;
            if (field == "type") {
                node["type"] = value;
                overrideLocs_[id + "/type"] = where;
            } else {
                if (!node["params"]) node["params"] = YAML::Node(YAML::NodeType::Map);
                node["params"][field] = value;
                overrideLocs_[id + "/" + field] = where;
            }
        }
    }

    void readPipelineParams(Pipeline& pipeline) {
        if (!params_.IsMap()) return;
        for (auto it = params_.begin(); it != params_.end(); ++it) {
            std::string name = it->first.Scalar();
            if (!isIdentifier(name))
                error(locOf(it->first.Mark()), "parameter name '" + name + "' is not an identifier");
            YAML::Emitter out;
            out << YAML::Flow << it->second;
            pipeline.params[name] = out.c_str();
        }
    }

    // Whether a parameter's value was given by --set: on the node itself, or through a pipeline
    // parameter its ${...} names.
    bool fromCommandLine(const std::string& nodeParam, const YAML::Node& raw) const {
        if (overrideLocs_.count(nodeParam)) return true;
        if (!raw.IsScalar()) return false;
        const std::string& text = raw.Scalar();
        for (std::sregex_iterator it(text.begin(), text.end(), kReference), end; it != end; ++it)
            if (overrideLocs_.count("params/" + (*it)[1].str())) return true;
        return false;
    }

    // A relative path typed on the command line means one relative to where the command runs,
    // not to the pipeline's folder (where paths written in the file resolve).
    static YAML::Node fromWorkingDirectory(const YAML::Node& value) {
        if (!value.IsScalar() || value.Scalar().empty() || std::filesystem::path(value.Scalar()).is_absolute())
            return value;
        return YAML::Node(std::filesystem::absolute(value.Scalar()).lexically_normal().string());
    }

    // Replaces ${name} by the pipeline parameter: a whole-scalar reference keeps the
    // parameter's YAML type (number, list, map); an embedded one splices its text.
    YAML::Node substitute(const YAML::Node& value, const SourceLoc& where, bool& ok) {
        if (value.IsSequence()) {
            YAML::Node copy(YAML::NodeType::Sequence);
            for (const YAML::Node& item : value) copy.push_back(substitute(item, where, ok));
            return copy;
        }
        if (value.IsMap()) {
            YAML::Node copy(YAML::NodeType::Map);
            for (auto it = value.begin(); it != value.end(); ++it)
                copy[it->first.Scalar()] = substitute(it->second, where, ok);
            return copy;
        }
        if (!value.IsScalar() || value.Scalar().find("${") == std::string::npos) return value;
        const std::string& text = value.Scalar();
        std::smatch match;
        auto lookup = [&](const std::string& name) -> YAML::Node {
            if (params_.IsMap() && params_[name]) return params_[name];
            std::vector<std::string> names;
            if (params_.IsMap())
                for (auto it = params_.begin(); it != params_.end(); ++it) names.push_back(it->first.Scalar());
            error(where, "unknown pipeline parameter '${" + name + "}'" + didYouMean(name, names));
            ok = false;
            return {};
        };
        if (std::regex_match(text, match, kReference)) {
            YAML::Node found = lookup(match[1]);
            return found ? YAML::Clone(found) : value;
        }
        std::string result;
        auto begin = text.cbegin();
        for (std::sregex_iterator it(text.begin(), text.end(), kReference), end; it != end; ++it) {
            result.append(begin, text.cbegin() + it->position());
            YAML::Node found = lookup((*it)[1]);
            if (found && !found.IsScalar()) {
                error(where, "parameter '${" + (*it)[1].str() + "}' is not a scalar and cannot be part of a string");
                ok = false;
            } else if (found) {
                result += found.Scalar();
            }
            begin = text.cbegin() + it->position() + it->length();
        }
        result.append(begin, text.cend());
        return YAML::Node(result);
    }

    std::optional<ParamValue> convert(const ParamDecl& decl, const YAML::Node& value, const std::string& owner,
                                      const SourceLoc& where) {
        std::string what = "parameter '" + decl.name + "' of " + owner;
        std::string unit = decl.unit.empty() ? "" : " (" + decl.unit + ")";
        auto expected = [&](const std::string& kind) {
            std::string got = value.IsScalar() ? "'" + value.Scalar() + "'" : value.IsSequence() ? "a list" : "a map";
            error(where, what + " expects " + kind + unit + ", got " + got);
            return std::nullopt;
        };
        auto inRange = [&](double x) {
            if ((decl.min && x < *decl.min) || (decl.max && x > *decl.max)) {
                std::ostringstream range;
                range << "[" << (decl.min ? displayText(*decl.min) : "-inf") << ", "
                      << (decl.max ? displayText(*decl.max) : "inf") << "]";
                error(where, what + " = " + displayText(x) + " is out of range " + range.str() + unit);
                return false;
            }
            return true;
        };
        switch (decl.kind) {
        case ParamKind::Bool: {
            bool b;
            if (!value.IsScalar() || !YAML::convert<bool>::decode(value, b)) return expected("true or false");
            return ParamValue(b);
        }
        case ParamKind::Int: {
            std::int64_t i;
            if (!value.IsScalar() || !parseInteger(value.Scalar(), i)) return expected("an integer");
            if (!inRange(static_cast<double>(i))) return std::nullopt;
            return ParamValue(i);
        }
        case ParamKind::Float: {
            double x;
            if (!value.IsScalar() || !parseDouble(value.Scalar(), x)) return expected("a finite number");
            if (!inRange(x)) return std::nullopt;
            return ParamValue(x);
        }
        case ParamKind::String:
        case ParamKind::Path:
            if (!value.IsScalar() || (decl.kind == ParamKind::Path && value.Scalar().empty()))
                return expected(decl.kind == ParamKind::Path ? "a file path" : "a string");
            return ParamValue(value.Scalar());
        case ParamKind::Enum: {
            if (!value.IsScalar()) return expected("one of " + join(decl.choices, "|"));
            const std::string& s = value.Scalar();
            if (std::find(decl.choices.begin(), decl.choices.end(), s) == decl.choices.end()) {
                error(where, what + " expects one of " + join(decl.choices, "|") + ", got '" + s + "'" +
                                 didYouMean(s, decl.choices));
                return std::nullopt;
            }
            return ParamValue(s);
        }
        case ParamKind::FloatList: return convertList(decl, value, where, expected, inRange);
        }
        return std::nullopt;
    }

    template <typename Expected, typename InRange>
    std::optional<ParamValue> convertList(const ParamDecl& decl, const YAML::Node& value, const SourceLoc& where,
                                          Expected expected, InRange inRange) {
        const std::string kind = "a number, a list of numbers or {from, to, step}";
        std::vector<double> list;
        double x;
        if (value.IsScalar()) {
            if (!parseDouble(value.Scalar(), x)) return expected(kind);
            list.push_back(x);
        } else if (value.IsSequence()) {
            for (const YAML::Node& item : value) {
                if (!item.IsScalar() || !parseDouble(item.Scalar(), x)) return expected(kind);
                list.push_back(x);
            }
        } else {
            double from, to, step;
            if (!value["from"] || !value["to"] || !value["step"] || value.size() != 3 ||
                !parseDouble(value["from"].Scalar(), from) || !parseDouble(value["to"].Scalar(), to) ||
                !parseDouble(value["step"].Scalar(), step))
                return expected(kind);
            if (step <= 0 || to < from || (to - from) / step > 100000) {
                error(where, "parameter '" + decl.name +
                                 "': {from, to, step} needs step > 0, to >= from "
                                 "and at most 100000 values");
                return std::nullopt;
            }
            // Inclusive of `to` up to rounding: 0.03..0.30 step 0.01 has 28 values.
            auto count = static_cast<std::size_t>(std::floor((to - from) / step + 1e-9)) + 1;
            for (std::size_t i = 0; i < count; ++i) list.push_back(from + static_cast<double>(i) * step);
        }
        if (list.empty()) return expected(kind);
        for (double item : list)
            if (!inRange(item)) return std::nullopt;
        return ParamValue(list);
    }

    void readNodes(Pipeline& pipeline) {
        if (!nodes_ || !nodes_.IsMap()) return;
        std::set<std::string> seen;
        for (auto it = nodes_.begin(); it != nodes_.end(); ++it) {
            std::string id = it->first.Scalar();
            SourceLoc where = locOf(it->first.Mark());
            if (!seen.insert(id).second) {
                error(where, "duplicate node id '" + id + "'");
                continue;
            }
            if (!isIdentifier(id))
                error(where, "node id '" + id + "' is not an identifier (letters, digits, '_', '-')");
            readNode(id, it->second, where, pipeline);
        }
    }

    void readNode(const std::string& id, const YAML::Node& body, const SourceLoc& where, Pipeline& pipeline) {
        static const std::vector<std::string> keys = {"type", "in", "params"};
        if (!body.IsMap()) {
            error(where, "node '" + id + "' must be a map {type, in, params}");
            return;
        }
        for (auto it = body.begin(); it != body.end(); ++it) {
            std::string key = it->first.Scalar();
            if (std::find(keys.begin(), keys.end(), key) == keys.end())
                error(locOf(it->first.Mark()), "unknown key '" + key + "' in node '" + id + "'" +
                                                   didYouMean(key, keys) + "; expected type, in, params");
        }
        YAML::Node typeNode = body["type"];
        if (!typeNode || !typeNode.IsScalar()) {
            error(where, "node '" + id + "' has no 'type'");
            return;
        }
        const std::string typeName = typeNode.Scalar();
        const NodeType* type = nodeTypes_.find(typeName);
        if (!type) {
            std::string near = nodeTypes_.nearest(typeName);
            error(locOfValue(id + "/type", typeNode),
                  "unknown node type '" + typeName + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
            return;
        }
        NodeInstance node;
        node.id = id;
        node.type = type;
        node.where = where;
        readParams(node, body["params"]);
        readInputs(node, body["in"]);
        pipeline.nodes.push_back(std::move(node));
    }

    void readParams(NodeInstance& node, const YAML::Node& params) {
        const NodeType& type = *node.type;
        std::string owner = node.id + " (" + type.name + ")";
        if (params && !params.IsMap()) {
            error(locOf(params.Mark()), "'params' of node '" + node.id + "' must be a map");
            return;
        }
        std::set<std::string> given;
        if (params) {
            for (auto it = params.begin(); it != params.end(); ++it) {
                std::string name = it->first.Scalar();
                SourceLoc where = locOfValue(node.id + "/" + name, it->second);
                if (!given.insert(name).second) {
                    error(locOf(it->first.Mark()), "parameter '" + name + "' of " + owner + " given twice");
                    continue;
                }
                const ParamDecl* decl = type.param(name);
                if (!decl) {
                    error(locOfValue(node.id + "/" + name, it->first),
                          "unknown parameter '" + name + "' for " + type.name + didYouMean(name, namesOf(type.params)));
                    continue;
                }
                bool ok = true;
                YAML::Node value = substitute(it->second, where, ok);
                if (!ok) continue;
                if (decl->kind == ParamKind::Path && fromCommandLine(node.id + "/" + name, it->second))
                    value = fromWorkingDirectory(value);
                // A substituted value's problems are reported where the ${...} is used.
                node.paramLocs[name] = where;
                if (auto converted = convert(*decl, value, owner, where)) node.params.set(name, *converted);
            }
        }
        for (const ParamDecl& decl : type.params) {
            if (given.count(decl.name)) continue;
            if (decl.defaultValue)
                node.params.set(decl.name, *decl.defaultValue);
            else
                error(node.where, "node '" + node.id + "' (" + type.name + ") needs parameter '" + decl.name + "' (" +
                                      paramKindName(decl.kind) + "): " + decl.doc);
        }
    }

    void readInputs(NodeInstance& node, const YAML::Node& inputs) {
        const NodeType& type = *node.type;
        if (inputs && !inputs.IsMap()) {
            error(locOf(inputs.Mark()), "'in' of node '" + node.id + "' must be a map of port: node.port");
            return;
        }
        if (inputs) {
            for (auto it = inputs.begin(); it != inputs.end(); ++it) {
                std::string port = it->first.Scalar();
                if (!type.input(port)) {
                    std::string ports = type.inputs.empty() ? "none" : join(namesOf(type.inputs), ", ");
                    error(locOf(it->first.Mark()), "unknown input port '" + port + "' on " + type.name +
                                                       didYouMean(port, namesOf(type.inputs)) +
                                                       "; its inputs: " + ports);
                    continue;
                }
                if (node.inputs.count(port)) {
                    error(locOf(it->first.Mark()), "input '" + port + "' of node '" + node.id + "' connected twice");
                    continue;
                }
                SourceLoc where = locOf(it->second.Mark());
                std::string ref = it->second.IsScalar() ? it->second.Scalar() : "";
                std::size_t dot = ref.find('.');
                if (dot == std::string::npos || dot == 0 || dot + 1 == ref.size()) {
                    error(where, "input '" + port + "' of node '" + node.id +
                                     "' must name an output as node.port, got '" + ref + "'");
                    continue;
                }
                node.inputs[port] = PortRef{ref.substr(0, dot), ref.substr(dot + 1), where};
            }
        }
        for (const PortDecl& decl : type.inputs)
            if (!decl.optional && !node.inputs.count(decl.name))
                error(node.where, "node '" + node.id + "' (" + type.name + ") is missing input '" + decl.name + "' (" +
                                      decl.type + ")");
    }

    const NodeInstance* findInstance(const Pipeline& pipeline, const std::string& id) const {
        for (const NodeInstance& node : pipeline.nodes)
            if (node.id == id) return &node;
        return nullptr;
    }

    // Checks that an output reference names an existing node and port; returns its type.
    const PortDecl* resolve(const Pipeline& pipeline, const PortRef& ref) {
        const NodeInstance* source = findInstance(pipeline, ref.node);
        if (!source) {
            // A node that failed to load has already been reported: don't pile up errors.
            if (findNode(ref.node)) return nullptr;
            error(ref.where, "no node '" + ref.node + "'" + didYouMean(ref.node, nodeIds()));
            return nullptr;
        }
        const PortDecl* port = source->type->output(ref.port);
        if (!port) {
            std::string ports = source->type->outputs.empty() ? "none" : join(namesOf(source->type->outputs), ", ");
            error(ref.where, "node '" + ref.node + "' (" + source->type->name + ") has no output '" + ref.port + "'" +
                                 didYouMean(ref.port, namesOf(source->type->outputs)) + "; its outputs: " + ports);
        }
        return port;
    }

    void resolveInputs(Pipeline& pipeline) {
        for (const NodeInstance& node : pipeline.nodes)
            for (const auto& [port, ref] : node.inputs) {
                const PortDecl* from = resolve(pipeline, ref);
                const PortDecl* to = node.type->input(port);
                if (from && to->type != from->type)
                    error(ref.where, "input '" + port + "' of node '" + node.id + "' (" + node.type->name +
                                         ") expects " + to->type + " but " + ref.str() + " is " + from->type);
            }
    }

    void readOutputs(Pipeline& pipeline) {
        if (!outputs_ || !outputs_.IsSequence()) return;
        for (const YAML::Node& item : outputs_) {
            SourceLoc where = locOf(item.Mark());
            std::string text = item.IsScalar() ? item.Scalar() : "";
            std::size_t dot = text.find('.');
            PortRef ref{text.substr(0, dot), dot == std::string::npos ? "" : text.substr(dot + 1), where};
            if (ref.port.empty()) {
                const NodeInstance* node = findInstance(pipeline, ref.node);
                if (!node && !findNode(ref.node))
                    error(where, "no node '" + ref.node + "'" + didYouMean(ref.node, nodeIds()));
                else if (node && !node->type->isSink())
                    for (const PortDecl& port : node->type->outputs)
                        pipeline.outputs.push_back(PortRef{ref.node, port.name, where});
                else if (node)
                    pipeline.outputs.push_back(ref);
                continue;
            }
            if (resolve(pipeline, ref)) pipeline.outputs.push_back(ref);
        }
    }

    // Depth-first search; a back edge closes a cycle, printed in full from where it starts.
    void sortTopologically(Pipeline& pipeline) {
        std::map<std::string, int> state; // 0 new, 1 on the stack, 2 done
        std::vector<std::string> stack, order;
        std::set<std::set<std::string>> reported;
        std::function<void(const NodeInstance&)> visit = [&](const NodeInstance& node) {
            state[node.id] = 1;
            stack.push_back(node.id);
            for (const auto& [port, ref] : node.inputs) {
                const NodeInstance* up = findInstance(pipeline, ref.node);
                if (!up) continue; // reported by resolveInputs
                if (state[up->id] == 1) {
                    auto start = std::find(stack.begin(), stack.end(), up->id);
                    std::vector<std::string> cycle(start, stack.end());
                    if (reported.insert(std::set<std::string>(cycle.begin(), cycle.end())).second) {
                        // Data flows from an input to its user, so print the cycle in that direction.
                        std::reverse(cycle.begin(), cycle.end());
                        error(ref.where, "cycle: " + join(cycle, " -> ") + " -> " + cycle.front());
                    }
                } else if (state[up->id] == 0) {
                    visit(*up);
                }
            }
            stack.pop_back();
            state[node.id] = 2;
            order.push_back(node.id);
        };
        for (const NodeInstance& node : pipeline.nodes)
            if (state[node.id] == 0) visit(node);
        if (!diagnostics_.empty()) return;
        std::vector<NodeInstance> sorted;
        for (const std::string& id : order) sorted.push_back(*findInstance(pipeline, id));
        pipeline.nodes = std::move(sorted);
    }

    std::string file_;
    const NodeRegistry& nodeTypes_;
    const std::vector<Override>& overrides_;
    std::vector<Diagnostic> diagnostics_;
    std::map<std::string, SourceLoc> overrideLocs_;
    YAML::Node params_, nodes_, outputs_;
};

} // namespace

PipelineError::PipelineError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(joinDiagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

const NodeInstance* Pipeline::find(const std::string& id) const {
    for (const NodeInstance& node : nodes)
        if (node.id == id) return &node;
    return nullptr;
}

Override Override::parse(const std::string& text) {
    std::size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        throw std::invalid_argument("--set expects key=value (name, node.param or node.type), got '" + text + "'");
    return {text.substr(0, eq), text.substr(eq + 1)};
}

Pipeline parsePipeline(const std::string& text, const std::string& fileName, const std::filesystem::path& baseDir,
                       const NodeRegistry& nodes, const std::vector<Override>& overrides) {
    return Loader(fileName, nodes, overrides).load(text, baseDir);
}

Pipeline loadPipeline(const std::filesystem::path& file, const NodeRegistry& nodes,
                      const std::vector<Override>& overrides) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw PipelineError({{SourceLoc{file.string(), 1, 1}, "cannot open pipeline file"}});
    std::stringstream text;
    text << in.rdbuf();
    std::filesystem::path base = std::filesystem::absolute(file).parent_path();
    return parsePipeline(text.str(), file.string(), base, nodes, overrides);
}

} // namespace soma::graph
