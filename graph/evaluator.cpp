#include "graph/evaluator.h"

#include <tbb/collaborative_call_once.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <chrono>
#include <ctime>
#include <functional>
#include <mutex>
#include <set>

namespace soma::graph {

using nlohmann::json;

const char* nodeStateName(NodeState state) {
    switch (state) {
    case NodeState::NotNeeded: return "not needed";
    case NodeState::MemoryHit: return "memory";
    case NodeState::DiskHit: return "cached";
    case NodeState::Computed: return "computed";
    case NodeState::Ran: return "ran";
    case NodeState::Failed: return "failed";
    }
    return "?";
}

std::size_t RunResult::count(NodeState state) const {
    std::size_t n = 0;
    for (const auto& [id, report] : nodes) n += report.state == state;
    return n;
}

json keyComponents(const NodeInstance& node, const NodeKey& key) {
    json params = json::object(), files = json::object(), inputs = json::object();
    for (const auto& [name, value] : node.params.all()) params[name] = displayText(value);
    for (const auto& [name, hash] : key.files) files[name] = hash.hex();
    for (const auto& [port, hash] : key.inputs)
        inputs[port] = {{"from", node.inputs.at(port).str()}, {"key", hash.hex()}};
    return {{"node", node.id},       {"type", node.type->name}, {"version", node.type->version},
            {"key", key.node.hex()}, {"params", params},        {"files", files},
            {"inputs", inputs}};
}

/// The mutable state of one run.
struct Evaluator::State {
    struct NodeRun {
        tbb::collaborative_once_flag once;
        std::map<std::string, ValuePtr> outputs;
        std::exception_ptr error;
        std::atomic<int> state{static_cast<int>(NodeState::NotNeeded)};
        double seconds = 0;
    };
    const Evaluator& self;
    const RunOptions& options;
    std::map<std::string, std::unique_ptr<NodeRun>> runs;
    std::mutex eventMutex;

    State(const Evaluator& e, const RunOptions& o) : self(e), options(o) {
        for (const NodeInstance& node : e.pipeline_.nodes) runs[node.id] = std::make_unique<NodeRun>();
    }

    void emit(NodeEvent event) {
        if (!options.onEvent) return;
        std::lock_guard<std::mutex> lock(eventMutex);
        options.onEvent(event);
    }

    // A node's reported state is the most expensive thing that happened to it.
    void raise(NodeRun& run, NodeState state) {
        int wanted = static_cast<int>(state), current = run.state.load();
        while (current < wanted && !run.state.compare_exchange_weak(current, wanted)) {}
    }

    ValuePtr pull(const std::string& id, const std::string& port) {
        const NodeInstance& node = *self.pipeline_.find(id);
        NodeRun& run = *runs.at(id);
        // Computed in this run: its outputs are held here, whatever the memory cache kept.
        if (run.state.load() == static_cast<int>(NodeState::Computed)) return run.outputs.at(port);
        const Hash128& key = self.keys_.at(id).outputs.at(port);
        if (self.memory_)
            if (ValuePtr value = self.memory_->get(key)) {
                raise(run, NodeState::MemoryHit);
                return value;
            }
        if (self.disk_) {
            const ValueType& type = *self.values_.find(node.type->output(port)->type);
            DiskCache::Loaded loaded = self.disk_->load(key, type);
            if (!loaded.warning.empty()) emit({NodeEvent::Warning, id, node.id + "." + port + ": " + loaded.warning});
            if (loaded.value) {
                if (self.memory_) self.memory_->put(key, loaded.value);
                raise(run, NodeState::DiskHit);
                return loaded.value;
            }
        }
        computeOnce(node);
        return run.outputs.at(port);
    }

    void computeOnce(const NodeInstance& node) {
        NodeRun& run = *runs.at(node.id);
        tbb::collaborative_call_once(run.once, [&] {
            try {
                compute(node, run);
            } catch (...) {
                run.error = std::current_exception();
                raise(run, NodeState::Failed);
            }
        });
        if (run.error) std::rethrow_exception(run.error);
    }

    std::map<std::string, ValuePtr> pullInputs(const NodeInstance& node) {
        std::vector<std::pair<std::string, PortRef>> wanted(node.inputs.begin(), node.inputs.end());
        std::vector<ValuePtr> values(wanted.size());
        tbb::parallel_for(std::size_t(0), wanted.size(),
                          [&](std::size_t i) { values[i] = pull(wanted[i].second.node, wanted[i].second.port); });
        std::map<std::string, ValuePtr> inputs;
        for (std::size_t i = 0; i < wanted.size(); ++i) inputs[wanted[i].first] = values[i];
        return inputs;
    }

    void compute(const NodeInstance& node, NodeRun& run) {
        std::map<std::string, ValuePtr> inputs = pullInputs(node);
        emit({NodeEvent::Started, node.id, node.type->name});
        auto start = std::chrono::steady_clock::now();
        auto progress = [&](double fraction, const std::string& what) {
            NodeEvent e{NodeEvent::Progress, node.id, what, fraction};
            e.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            // A linear extrapolation: nodes report fractions of their work, not of their stages.
            if (fraction >= 0.02) e.remaining = e.elapsed * (1 - fraction) / fraction;
            emit(e);
        };
        ComputeContext context(
            *node.type, node.id, self.keys_.at(node.id).node.hex(), node.params, std::move(inputs),
            self.pipeline_.baseDir, progress,
            [&](const std::string& message) {
            emit({NodeEvent::Warning, node.id, message});
            },
            options.cancel);
        try {
            // Isolation keeps this thread from picking up an unrelated node's task while it
            // waits inside the compute function's own parallel loops.
            tbb::this_task_arena::isolate([&] { node.type->compute(context); });
        } catch (const std::exception& e) {
            throw std::runtime_error("node '" + node.id + "' (" + node.type->name + ") failed: " + e.what());
        }
        run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        for (const PortDecl& port : node.type->outputs)
            if (!context.outputs().count(port.name))
                throw std::logic_error("node '" + node.id + "' (" + node.type->name + ") did not set output '" +
                                       port.name + "'");
        run.outputs = context.outputs();
        if (!node.type->isSink()) cache(node, run);
        raise(run, node.type->isSink() ? NodeState::Ran : NodeState::Computed);
        emit({NodeEvent::Finished,
              node.id,
              {},
              1.0,
              node.type->isSink() ? NodeState::Ran : NodeState::Computed,
              run.seconds});
    }

    /// The nodes that must compute for `targets`: those with a wanted output in neither cache,
    /// and, below them, the nodes whose outputs they need that are missing too.
    std::set<std::string> nodesToCompute(const std::vector<PortRef>& targets) {
        std::set<std::string> compute;
        std::set<std::pair<std::string, std::string>> seen;
        std::function<void(const std::string&, const std::string&)> want =
            [&](const std::string& id, const std::string& port) {
            if (compute.count(id) || !seen.emplace(id, port).second) return;
            if (!port.empty() && available(self.keys_.at(id).outputs.at(port))) return;
            compute.insert(id);
            for (const auto& [name, ref] : self.pipeline_.find(id)->inputs) want(ref.node, ref.port);
        };
        for (const PortRef& target : targets) want(target.node, target.port);
        return compute;
    }

    bool available(const Hash128& key) const {
        return (self.memory_ && self.memory_->get(key)) || (self.disk_ && self.disk_->contains(key));
    }

    /// Computes `ids` as a dataflow: a node starts once the nodes it takes inputs from are done,
    /// so no compute waits for another inside its once-flag. A thread waiting there can help only
    /// with that node's tasks, not with the loops of the node it waits for (a chain of nodes pulled
    /// by several targets ran on one thread: the default job's remesh took 15.7 s, not 8.4 s).
    /// Failures are kept in their NodeRun; the targets' pulls report them.
    void computeInOrder(const std::set<std::string>& ids) {
        const std::vector<std::string> order(ids.begin(), ids.end());
        std::map<std::string, std::size_t> index;
        for (std::size_t i = 0; i < order.size(); ++i) index[order[i]] = i;
        std::vector<std::atomic<int>> pending(order.size());
        std::vector<std::vector<std::size_t>> dependents(order.size());
        for (std::size_t i = 0; i < order.size(); ++i) {
            std::set<std::size_t> from;
            for (const auto& [name, ref] : self.pipeline_.find(order[i])->inputs)
                if (index.count(ref.node)) from.insert(index.at(ref.node));
            pending[i] = int(from.size());
            for (std::size_t j : from) dependents[j].push_back(i);
        }
        tbb::task_group group;
        std::function<void(std::size_t)> start = [&](std::size_t i) {
            group.run([&, i] {
                try {
                    computeOnce(*self.pipeline_.find(order[i]));
                } catch (...) {
                    return;
                }
                for (std::size_t next : dependents[i])
                    if (--pending[next] == 0) start(next);
            });
        };
        for (std::size_t i = 0; i < order.size(); ++i)
            if (pending[i] == 0) start(i);
        group.wait();
    }

    void cache(const NodeInstance& node, const NodeRun& run) {
        const NodeKey& key = self.keys_.at(node.id);
        json manifest = keyComponents(node, key);
        manifest["pipeline"] = self.pipeline_.name;
        manifest["compute_seconds"] = run.seconds;
        manifest["created"] = static_cast<std::int64_t>(std::time(nullptr));
        for (const auto& [port, value] : run.outputs) {
            const Hash128& outputKey = key.outputs.at(port);
            if (self.memory_) self.memory_->put(outputKey, value);
            if (!self.disk_) continue;
            manifest["port"] = port;
            try {
                self.disk_->store(outputKey, *value, *self.values_.find(value->typeName()), manifest);
            } catch (const std::exception& e) {
                // The result is still good in memory; a later run will recompute it.
                emit({NodeEvent::Warning, node.id, std::string("could not write cache entry: ") + e.what()});
            }
        }
    }
};

Evaluator::Evaluator(const Pipeline& pipeline, const ValueTypeRegistry& values, DiskCache* disk, MemoryCache* memory,
                     FileHashes& files)
    : pipeline_(pipeline), values_(values), disk_(disk), memory_(memory), keys_(computeKeys(pipeline, files)) {
    for (const NodeInstance& node : pipeline.nodes)
        for (const PortDecl& port : node.type->outputs)
            if (!values.find(port.type))
                throw std::logic_error(node.type->name + "." + port.name + ": unregistered value type " + port.type);
}

Evaluator::~Evaluator() = default;

RunResult Evaluator::run(const RunOptions& options) {
    State state(*this, options);
    const std::vector<PortRef>& targets = options.targets.empty() ? pipeline_.outputs : options.targets;
    std::vector<ValuePtr> values(targets.size());
    RunResult result;
    int jobs = options.jobs > 0 ? options.jobs : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(jobs);
    try {
        arena.execute([&] {
            state.computeInOrder(state.nodesToCompute(targets));
            tbb::parallel_for(std::size_t(0), targets.size(), [&](std::size_t i) {
                const PortRef& target = targets[i];
                if (target.port.empty())
                    state.computeOnce(*pipeline_.find(target.node)); // a sink
                else
                    values[i] = state.pull(target.node, target.port);
            });
        });
    } catch (const std::exception& e) {
        result.ok = false;
        result.error = e.what();
    }
    for (std::size_t i = 0; i < targets.size(); ++i)
        if (values[i]) result.values[targets[i].str()] = values[i];
    for (const NodeInstance& node : pipeline_.nodes) {
        const State::NodeRun& run = *state.runs.at(node.id);
        result.nodes[node.id] = {static_cast<NodeState>(run.state.load()), run.seconds};
        if (disk_ && run.state.load() != static_cast<int>(NodeState::NotNeeded) && result.ok) {
            try {
                disk_->recordRun(pipeline_.name, node.id, keyComponents(node, keys_.at(node.id)));
            } catch (const std::exception&) {
                // Only `soma explain` reads this record; a run never fails for it.
            }
        }
    }
    return result;
}

} // namespace soma::graph
