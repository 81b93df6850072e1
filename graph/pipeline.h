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
    std::string file; ///< the pipeline file, or "--set key=value" for a command-line override
    int line = 0;     ///< 1-based; 0 when the location is a command-line override
    int column = 0;   ///< 1-based
    /// \brief "file:line:col"; "command line: --set ..." when line is 0.
    std::string str() const;
};

struct Diagnostic {
    SourceLoc where;
    std::string message;
    /// \brief "file:line:col: error: message".
    std::string str() const { return where.str() + ": error: " + message; }
};

/// All problems found in a pipeline; what() lists them one per line.
class PipelineError : public std::runtime_error {
public:
    /// \param diagnostics every problem found (at least one)
    explicit PipelineError(std::vector<Diagnostic> diagnostics);
    /// \brief The problems, in the order found.
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

private:
    std::vector<Diagnostic> diagnostics_;
};

/// "node.port"; an empty port in Pipeline::outputs names a sink node.
struct PortRef {
    std::string node, port;
    SourceLoc where;
    /// \brief "node.port", or "node" for a sink.
    std::string str() const { return port.empty() ? node : node + "." + port; }
};

struct NodeInstance {
    std::string id;
    const NodeType* type = nullptr;
    Params params;                         ///< every declared parameter, resolved
    std::map<std::string, PortRef> inputs; ///< input port -> upstream output
    SourceLoc where;
    std::map<std::string, SourceLoc> paramLocs; ///< where each given parameter was written
};

struct Pipeline {
    std::string name;
    std::filesystem::path file;
    std::filesystem::path baseDir;             ///< relative paths in parameters resolve here
    std::map<std::string, std::string> params; ///< pipeline-level parameters, as written
    std::vector<NodeInstance> nodes;           ///< topological order: inputs before users
    std::vector<PortRef> outputs;              ///< what `soma run` produces

    /// \brief The node with id `id`, or nullptr.
    /// \param id a node id
    const NodeInstance* find(const std::string& id) const;
};

/// A --set override: `name=value` (pipeline parameter), `node.param=value`, `node.type=T`.
struct Override {
    std::string key, value;
    /// \brief Splits `text` at its first '='.
    /// \param text "key=value", as given to --set
    /// \throw std::invalid_argument when there is no '=' or the key is empty
    static Override parse(const std::string& text); ///< throws std::invalid_argument
    /// \brief "--set key=value".
    std::string str() const { return "--set " + key + "=" + value; }
};

/// \brief A pipeline shipped in pipelines/: the working folder's copy first (so an edited pipeline
/// is used), else the installed one.
/// \param file its file name ("validate_subject.yaml")
std::filesystem::path shippedPipeline(const std::string& file);

/// \brief Loads, substitutes, overrides and validates a pipeline file.
/// \param file      the YAML file; its folder becomes Pipeline::baseDir
/// \param nodes     the node types the pipeline may use
/// \param overrides --set overrides, applied in order; empty: none
/// \throw PipelineError listing every problem (file:line:col), or one for a file that cannot be
///        opened
Pipeline loadPipeline(const std::filesystem::path& file, const NodeRegistry& nodes,
                      const std::vector<Override>& overrides = {});

/// \brief As loadPipeline, from text already in memory.
/// \param text      the YAML
/// \param fileName  used in messages only
/// \param baseDir   where relative paths in parameters resolve
/// \param nodes     the node types the pipeline may use
/// \param overrides --set overrides, applied in order; empty: none
/// \throw PipelineError listing every problem
Pipeline parsePipeline(const std::string& text, const std::string& fileName, const std::filesystem::path& baseDir,
                       const NodeRegistry& nodes, const std::vector<Override>& overrides = {});

} // namespace soma::graph
