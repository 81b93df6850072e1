#pragma once
// Node types for engine tests: numbers in, numbers out, with compute counters and delays, so
// the tests assert on what the engine did rather than on geometry.

#include "graph/registry.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

namespace soma::test {

class Number : public graph::Value {
public:
    static constexpr const char* kTypeName = "Number";
    explicit Number(double v) : value(v) {}
    const std::string& typeName() const override {
        static const std::string name = kTypeName;
        return name;
    }
    graph::Hash128 contentHash() const override { return graph::hashBytes(&value, sizeof value); }
    std::size_t byteSize() const override { return sizeof(*this); }
    double value;
};

/// Counts computes per node id, from any thread.
struct ComputeLog {
    std::mutex mutex;
    std::map<std::string, int> computes;
    void record(const std::string& id) {
        std::lock_guard<std::mutex> lock(mutex);
        ++computes[id];
    }
    int count(const std::string& id) {
        std::lock_guard<std::mutex> lock(mutex);
        return computes.count(id) ? computes[id] : 0;
    }
    int total() {
        std::lock_guard<std::mutex> lock(mutex);
        int n = 0;
        for (auto& [id, c] : computes) n += c;
        return n;
    }
    void clear() {
        std::lock_guard<std::mutex> lock(mutex);
        computes.clear();
    }
};

inline graph::ValueType numberType() {
    graph::ValueType t;
    t.name = Number::kTypeName;
    t.doc = "a double, as text";
    t.save = [](const graph::Value& v, const std::filesystem::path& dir, const std::string& stem) {
        std::ofstream(dir / (stem + ".txt")) << std::hexfloat << static_cast<const Number&>(v).value;
        return std::vector<std::string>{stem + ".txt"};
    };
    t.load = [](const std::filesystem::path& dir, const std::string& stem) -> graph::ValuePtr {
        std::ifstream in(dir / (stem + ".txt"));
        std::string text;
        if (!(in >> text)) throw graph::ValueLoadError("empty number file");
        return std::make_shared<Number>(std::strtod(text.c_str(), nullptr));
    };
    return t;
}

inline double num(const graph::ValuePtr& v) { return graph::valueAs<Number>(v)->value; }

/// test.const (value) -> out; test.add (a, b?, offset, delay_ms) -> sum; test.scale (in, factor) -> out;
/// test.mul shares test.scale's interface; test.threads -> out (threads its loop ran on); test.fail
/// always throws; test.sink writes a file.
inline void registerTestNodes(graph::Registries& r, ComputeLog& log) {
    r.values.add(numberType());
    auto delay = [](const graph::ComputeContext& ctx) {
        std::this_thread::sleep_for(std::chrono::milliseconds(ctx.params().integer("delay_ms")));
    };
    r.nodes.add("test.const", [&log, delay](graph::NodeBuilder& b) {
        b.doc("a constant").compute([&log, delay](graph::ComputeContext& ctx) {
            log.record(ctx.nodeId());
            delay(ctx);
            ctx.setOutput("out", std::make_shared<Number>(ctx.params().number("value")));
        });
        b.output("out", "Number").doc("the value");
        b.number("value", 1.0).range(-1000, 1000).unit("m").doc("the constant");
        b.integer("delay_ms", 0).range(0, 60000).unit("ms").doc("sleep before returning");
    });
    r.nodes.add("test.add", [&log, delay](graph::NodeBuilder& b) {
        b.doc("a + b + offset").compute([&log, delay](graph::ComputeContext& ctx) {
            log.record(ctx.nodeId());
            delay(ctx);
            double b = ctx.hasInput("b") ? num(ctx.input("b")) : 0.0;
            ctx.setOutput("sum", std::make_shared<Number>(num(ctx.input("a")) + b + ctx.params().number("offset")));
        });
        b.input("a", "Number").doc("first term");
        b.input("b", "Number").optional().doc("second term");
        b.output("sum", "Number").doc("the sum");
        b.number("offset", 0.0).doc("added to the sum");
        b.integer("delay_ms", 0).range(0, 60000).unit("ms").doc("sleep before returning");
    });
    for (const char* name : {"test.scale", "test.mul"}) {
        bool isScale = std::string(name) == "test.scale";
        r.nodes.add(name, [&log, isScale](graph::NodeBuilder& b) {
            b.doc("in * factor (test.mul: in * factor * 2)").interface("test.unary").version(isScale ? 1 : 3);
            b.compute([&log, isScale](graph::ComputeContext& ctx) {
                log.record(ctx.nodeId());
                ctx.setOutput("out", std::make_shared<Number>(num(ctx.input("in")) * ctx.params().number("factor") *
                                                              (isScale ? 1 : 2)));
            });
            b.input("in", "Number").doc("input");
            b.output("out", "Number").doc("scaled");
            b.number("factor", 2.0).range(0, 100).doc("multiplier");
        });
    }
    r.nodes.add("test.threads", [&log](graph::NodeBuilder& b) {
        b.doc("how many threads ran its parallel loop").compute([&log](graph::ComputeContext& ctx) {
            log.record(ctx.nodeId());
            std::mutex mutex;
            std::set<std::thread::id> threads;
            tbb::parallel_for(0, 64, [&](int) {
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
                std::lock_guard<std::mutex> lock(mutex);
                threads.insert(std::this_thread::get_id());
            });
            ctx.setOutput("out", std::make_shared<Number>(double(threads.size())));
        });
        b.output("out", "Number").doc("distinct threads seen by a 64-step parallel_for");
    });
    r.nodes.add("test.fail", [](graph::NodeBuilder& b) {
        b.doc("always fails").compute([](graph::ComputeContext&) { throw graph::NodeError("deliberate failure"); });
        b.input("in", "Number").doc("input");
        b.output("out", "Number").doc("never produced");
    });
    r.nodes.add("test.options", [](graph::NodeBuilder& b) {
        b.doc("every parameter kind").compute([](graph::ComputeContext& ctx) {
            ctx.setOutput("out", std::make_shared<Number>(static_cast<double>(ctx.params().numbers("radii").size())));
        });
        b.output("out", "Number").doc("number of radii");
        b.boolean("flag", false).doc("a flag");
        b.integer("count", 3).range(1, 10).doc("an integer");
        b.choice("mode", "fast", {"fast", "exact"}).doc("a choice");
        b.numbers("radii", {0.1}).range(0, 1).unit("m").doc("a list");
        b.text("label", "x").doc("a string");
    });
    r.nodes.add("test.needs_file", [](graph::NodeBuilder& b) {
        b.doc("reads a file").compute([](graph::ComputeContext& ctx) {
            std::ifstream in(ctx.path("path"));
            double v = 0;
            in >> v;
            ctx.setOutput("out", std::make_shared<Number>(v));
        });
        b.output("out", "Number").doc("the number in the file");
        b.path("path").doc("a text file holding a number");
    });
}

} // namespace soma::test
