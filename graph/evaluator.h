#pragma once
/// \file evaluator.h
/// \brief Lazy pull evaluation of a pipeline on TBB, through the memory and disk caches.
///
/// Only what the targets need is touched: a cached output is loaded and its producer never
/// runs, nor anything upstream of it. Independent inputs are pulled in parallel; a node that
/// several branches need at once is computed once while the others help (collaborative_call_once).

#include "graph/cache.h"
#include "graph/keys.h"
#include "graph/pipeline.h"

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace soma::graph {

enum class NodeState { NotNeeded, MemoryHit, DiskHit, Computed, Ran, Failed };
/// \brief The state's name for logs and manifests.
/// \param state any state
const char* nodeStateName(NodeState state);

struct NodeEvent {
    enum Kind { Started, Progress, Finished, Warning } kind;
    std::string node;
    std::string message;                    ///< warning text, progress note, or failure
    double fraction = 0;                    ///< Progress only
    NodeState state = NodeState::NotNeeded; ///< Finished only
    double seconds = 0;                     ///< Finished only
    double elapsed = 0;                     ///< Progress only: seconds since the node started
    double remaining = -1; ///< Progress only: estimated seconds left (elapsed x (1 - f) / f), -1 until 2% done
};

struct RunOptions {
    std::vector<PortRef> targets;                  ///< empty: the pipeline's outputs
    int jobs = 0;                                  ///< worker threads; 0: all cores
    std::function<void(const NodeEvent&)> onEvent; ///< called from worker threads, serialised
    const std::atomic<bool>* cancel = nullptr;
};

struct NodeReport {
    NodeState state = NodeState::NotNeeded;
    double seconds = 0;
};

struct RunResult {
    bool ok = true;
    std::string error;                       ///< the first node failure, naming the node
    std::map<std::string, ValuePtr> values;  ///< "node.port" -> value, for each target
    std::map<std::string, NodeReport> nodes; ///< every node of the pipeline
    /// \brief How many nodes ended in `state`.
    /// \param state the state to count
    std::size_t count(NodeState state) const;
};

class Evaluator {
public:
    /// \brief Computes every node's key up front (so file parameters are hashed once).
    /// \param pipeline a loaded pipeline, kept by reference
    /// \param values   the value types, kept by reference
    /// \param disk     the disk cache; null: no caching on disk
    /// \param memory   the memory cache; null: no caching in memory
    /// \param files    file content hashes, used while the keys are computed
    /// \throw PipelineError when a file parameter cannot be read (computeKeys)
    /// \throw std::logic_error when an output port's value type is not registered
    Evaluator(const Pipeline& pipeline, const ValueTypeRegistry& values, DiskCache* disk, MemoryCache* memory,
              FileHashes& files);
    ~Evaluator();
    /// \brief Every node's key, by node id.
    const std::map<std::string, NodeKey>& keys() const { return keys_; }
    /// \brief Pulls the targets, computing only what neither cache holds.
    /// \param options targets, threads, event callback, cancellation flag
    /// \return the targets' values and every node's state; a node failure (or cancellation) does
    ///         not throw: it sets ok = false and error, naming the node
    RunResult run(const RunOptions& options);

private:
    struct State;
    const Pipeline& pipeline_;
    const ValueTypeRegistry& values_;
    DiskCache* disk_;
    MemoryCache* memory_;
    std::map<std::string, NodeKey> keys_;
};

/// \brief The components of a node's key as JSON (for manifests and `soma explain`).
/// \param node the node instance
/// \param key  its key, from Evaluator::keys()
nlohmann::json keyComponents(const NodeInstance& node, const NodeKey& key);

} // namespace soma::graph
