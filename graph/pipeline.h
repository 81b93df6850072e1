#pragma once
/// \file pipeline.h
/// \brief YAML pipelines: load, substitute ${params}, apply --set overrides, and validate
/// everything before anything runs, reporting every problem at once as file:line:col.

#include "graph/node.h"

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace soma::graph {

struct SourceLoc {
    std::string file;  ///< the pipeline file, or "--set key=value" for a command-line override
    int line = 0;      ///< 1-based; 0 when the location is a command-line override
    int column = 0;    ///< 1-based
    std::string str() const;
};

struct Diagnostic {
    SourceLoc where;
    std::string message;
    std::string str() const { return where.str() + ": error: " + message; }
};

/// All problems found in a pipeline; what() lists them one per line.
class PipelineError : public std::runtime_error {
public:
    explicit PipelineError(std::vector<Diagnostic> diagnostics);
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

private:
    std::vector<Diagnostic> diagnostics_;
};

/// "node.port"; an empty port in Pipeline::outputs names a sink node.
struct PortRef {
    std::string node, port;
    SourceLoc where;
    std::string str() const { return port.empty() ? node : node + "." + port; }
};

struct NodeInstance {
    std::string id;
    const NodeType* type = nullptr;
    Params params;                        ///< every declared parameter, resolved
    std::map<std::string, PortRef> inputs; ///< input port -> upstream output
    SourceLoc where;
    std::map<std::string, SourceLoc> paramLocs; ///< where each given parameter was written
};

struct Pipeline {
    std::string name;
    std::filesystem::path file;
    std::filesystem::path baseDir;           ///< relative paths in parameters resolve here
    std::map<std::string, std::string> params; ///< pipeline-level parameters, as written
    std::vector<NodeInstance> nodes;         ///< topological order: inputs before users
    std::vector<PortRef> outputs;            ///< what `soma run` produces

    const NodeInstance* find(const std::string& id) const;
};

/// A --set override: `name=value` (pipeline parameter), `node.param=value`, `node.type=T`.
struct Override {
    std::string key, value;
    static Override parse(const std::string& text); ///< throws std::invalid_argument
    std::string str() const { return "--set " + key + "=" + value; }
};

Pipeline loadPipeline(const std::filesystem::path& file, const NodeRegistry& nodes,
                      const std::vector<Override>& overrides = {});

/// As loadPipeline, from text already in memory (fileName is used in messages only).
Pipeline parsePipeline(const std::string& text, const std::string& fileName, const std::filesystem::path& baseDir,
                       const NodeRegistry& nodes, const std::vector<Override>& overrides = {});

} // namespace soma::graph
