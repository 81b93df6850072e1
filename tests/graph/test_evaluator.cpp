// The evaluator and caches: lazy, incremental, parallel, and never trusting a damaged entry.
#include "graph/evaluator.h"
#include "tests/graph/per_test_dir.h"
#include "tests/graph/test_nodes.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace soma::test {
namespace {

namespace fs = std::filesystem;
using graph::NodeState;

// a -> s -> t, and b -> u; "slow" branches for the parallelism test.
const char* kPipeline = R"(pipeline: chain
params: {k: 3}
nodes:
  a: {type: test.const, params: {value: 2}}
  b: {type: test.const, params: {value: 10}}
  s: {type: test.scale, in: {in: a.out}, params: {factor: '${k}'}}
  t: {type: test.add, in: {a: s.out, b: b.out}}
  u: {type: test.add, in: {a: b.out}, params: {offset: 1}}
  unused: {type: test.add, in: {a: a.out}}
outputs: [t.sum, u.sum]
)";

class Evaluation : public ScratchDirTest {
protected:
    Evaluation() : ScratchDirTest("soma-eval-") { registerTestNodes(registries, log); }

    // A fresh process's view: new memory cache, same disk cache.
    graph::RunResult run(const std::string& yaml, const std::vector<graph::Override>& overrides = {},
                         std::vector<std::string>* warnings = nullptr) {
        graph::Pipeline p = graph::parsePipeline(yaml, "p.yaml", cacheDir, registries.nodes, overrides);
        graph::DiskCache disk(cacheDir);
        graph::MemoryCache memory(1 << 20);
        graph::FileHashes files;
        graph::Evaluator evaluator(p, registries.values, &disk, &memory, files);
        graph::RunOptions options;
        options.onEvent = [&](const graph::NodeEvent& e) {
            if (e.kind == graph::NodeEvent::Warning && warnings) warnings->push_back(e.message);
        };
        graph::RunResult result = evaluator.run(options);
        lastKeys = evaluator.keys();
        return result;
    }

    fs::path entryOf(const std::string& node, const std::string& port) {
        std::string hex = lastKeys.at(node).outputs.at(port).hex();
        return cacheDir / "objects" / hex.substr(0, 2) / hex.substr(2);
    }

    // After a cache entry was damaged: a rerun recomputes `node` (once), gets `value` on `output`
    // and warns once, with each of `says` in the warning.
    void expectRecomputedWithOneWarning(const std::string& node, const std::string& output, double value,
                                        std::initializer_list<const char*> says) {
        log.clear();
        std::vector<std::string> warnings;
        graph::RunResult r = run(kPipeline, {}, &warnings);
        ASSERT_TRUE(r.ok) << r.error;
        EXPECT_EQ(num(r.values.at(output)), value);
        EXPECT_EQ(log.count(node), 1);
        ASSERT_EQ(warnings.size(), 1u);
        for (const char* part : says) EXPECT_NE(warnings[0].find(part), std::string::npos) << warnings[0];
    }

    const fs::path& cacheDir = dir; ///< the disk cache's folder
    graph::Registries registries;
    ComputeLog log;
    std::map<std::string, graph::NodeKey> lastKeys;
};

TEST_F(Evaluation, ComputesOnlyWhatTheOutputsNeed) {
    graph::RunResult r = run(kPipeline);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(num(r.values.at("t.sum")), 2 * 3 + 10);
    EXPECT_EQ(num(r.values.at("u.sum")), 11);
    EXPECT_EQ(log.count("unused"), 0);
    EXPECT_EQ(r.nodes.at("unused").state, NodeState::NotNeeded);
    EXPECT_EQ(log.count("b"), 1); // needed by two branches, computed once
    EXPECT_EQ(log.total(), 5);
}

TEST_F(Evaluation, UnchangedRerunComputesNothing) {
    ASSERT_TRUE(run(kPipeline).ok);
    log.clear();
    graph::RunResult r = run(kPipeline);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(log.total(), 0);
    EXPECT_EQ(num(r.values.at("t.sum")), 16);
    // The outputs came from disk; their producers' inputs were never even loaded.
    EXPECT_EQ(r.nodes.at("t").state, NodeState::DiskHit);
    EXPECT_EQ(r.nodes.at("a").state, NodeState::NotNeeded);
}

TEST_F(Evaluation, EditingOneParameterRecomputesThatNodeAndItsDescendantsOnly) {
    ASSERT_TRUE(run(kPipeline).ok);
    log.clear();
    graph::RunResult r = run(kPipeline, {{"s.factor", "5"}});
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(num(r.values.at("t.sum")), 2 * 5 + 10);
    EXPECT_EQ(log.count("s"), 1);
    EXPECT_EQ(log.count("t"), 1);
    EXPECT_EQ(log.total(), 2); // a and b come from the cache, u is untouched
    EXPECT_EQ(r.nodes.at("a").state, NodeState::DiskHit);
    EXPECT_EQ(r.nodes.at("u").state, NodeState::DiskHit);
}

TEST_F(Evaluation, PipelineParameterChangesOnlyItsUsers) {
    ASSERT_TRUE(run(kPipeline).ok);
    log.clear();
    ASSERT_TRUE(run(kPipeline, {{"k", "4"}}).ok);
    EXPECT_EQ(log.count("s") + log.count("t"), 2);
    EXPECT_EQ(log.total(), 2);
}

TEST_F(Evaluation, SwappingTypeKeepsUpstreamEntries) {
    ASSERT_TRUE(run(kPipeline).ok);
    log.clear();
    graph::RunResult r = run(kPipeline, {{"s.type", "test.mul"}});
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(num(r.values.at("t.sum")), 2 * 3 * 2 + 10);
    EXPECT_EQ(log.count("s") + log.count("t"), 2);
    EXPECT_EQ(log.total(), 2);
    // And swapping back finds the original entries again.
    log.clear();
    ASSERT_TRUE(run(kPipeline).ok);
    EXPECT_EQ(log.total(), 0);
}

// SOMA_CACHE_SALT: an experiment on one node type's code recomputes that type's nodes and what
// depends on them, and nothing else; without the variable the keys are the unsalted ones.
TEST_F(Evaluation, ACacheSaltForOneNodeTypeRecomputesItsNodesAndTheirDescendantsOnly) {
    EXPECT_EQ(graph::cacheSalt("test.scale=try2", "test.scale"), "test.scale=try2;");
    EXPECT_EQ(graph::cacheSalt("test.scale=try2", "test.add"), "");
    EXPECT_EQ(graph::cacheSalt("all,test.add=x", "test.add"), "*=all;test.add=x;");
    ASSERT_TRUE(run(kPipeline).ok);
    const auto unsalted = lastKeys;
    log.clear();
    ::setenv("SOMA_CACHE_SALT", "test.scale=try2", 1);
    graph::RunResult r = run(kPipeline);
    ::unsetenv("SOMA_CACHE_SALT");
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(log.count("s") + log.count("t"), 2);
    EXPECT_EQ(log.total(), 2);
    EXPECT_NE(lastKeys.at("s").node.hex(), unsalted.at("s").node.hex());
    EXPECT_EQ(lastKeys.at("a").node.hex(), unsalted.at("a").node.hex());
    log.clear();
    ASSERT_TRUE(run(kPipeline).ok);
    EXPECT_EQ(log.total(), 0);
    EXPECT_EQ(lastKeys.at("s").node.hex(), unsalted.at("s").node.hex());
}

TEST_F(Evaluation, TruncatedPayloadIsRecomputedWithAWarning) {
    ASSERT_TRUE(run(kPipeline).ok);
    fs::path payload = entryOf("t", "sum") / "value.txt";
    fs::resize_file(payload, fs::file_size(payload) / 2);
    ASSERT_NO_FATAL_FAILURE(expectRecomputedWithOneWarning("t", "t.sum", 16, {"damaged", "value.txt has"}));
    // The recomputed entry is good again.
    log.clear();
    std::vector<std::string> warnings;
    ASSERT_TRUE(run(kPipeline, {}, &warnings).ok);
    EXPECT_EQ(log.total(), 0);
    EXPECT_TRUE(warnings.empty());
}

TEST_F(Evaluation, GarbledManifestIsRecomputedWithAWarning) {
    ASSERT_TRUE(run(kPipeline).ok);
    std::ofstream(entryOf("u", "sum") / "manifest.json") << "{\"format\": 1, \"key\": [garbage";
    expectRecomputedWithOneWarning("u", "u.sum", 11, {"manifest"});
}

TEST_F(Evaluation, EntryOfTheWrongTypeIsNotTrusted) {
    ASSERT_TRUE(run(kPipeline).ok);
    fs::path manifest = entryOf("u", "sum") / "manifest.json";
    std::stringstream text;
    text << std::ifstream(manifest).rdbuf();
    std::string edited = text.str();
    edited.replace(edited.find("\"Number\""), 8, "\"Mesh\"");
    std::ofstream(manifest) << edited;
    expectRecomputedWithOneWarning("u", "u.sum", 11, {"holds a Mesh, expected a Number"});
}

TEST_F(Evaluation, SameSizeCorruptionIsCaughtByTheChecksum) {
    ASSERT_TRUE(run(kPipeline).ok);
    fs::path payload = entryOf("t", "sum") / "value.txt";
    std::string text;
    std::getline(std::ifstream(payload), text);
    text[text.size() - 1] = text.back() == '0' ? '1' : '0';
    std::ofstream(payload) << text;
    expectRecomputedWithOneWarning("t", "t.sum", 16, {"checksum"});
}

TEST_F(Evaluation, IndependentBranchesRunInParallel) {
    if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "needs 2 cores";
    const char* yaml = R"(pipeline: par
nodes:
  x: {type: test.const, params: {value: 1, delay_ms: 600}}
  y: {type: test.const, params: {value: 2, delay_ms: 600}}
  z: {type: test.add, in: {a: x.out, b: y.out}}
outputs: [z.sum]
)";
    auto start = std::chrono::steady_clock::now();
    graph::RunResult r = run(yaml);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(num(r.values.at("z.sum")), 3);
    // Serial would take 1.2 s; sleeping nodes overlap even on a loaded machine.
    EXPECT_LT(seconds, 1.0) << "two 0.6 s branches took " << seconds << " s";
}

// Two targets over one chain: while one thread computes the chain, the other must not sit in a
// node's once-flag, where it could help only that node (every node then ran on one thread).
TEST_F(Evaluation, NodeBelowSeveralTargetsRunsItsLoopsOnAllThreads) {
    if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "needs 2 cores";
    const char* yaml = R"(pipeline: chain
nodes:
  t: {type: test.threads}
  x: {type: test.add, in: {a: t.out}}
  y: {type: test.add, in: {a: x.sum}}
  z: {type: test.add, in: {a: x.sum}}
outputs: [y.sum, z.sum, x.sum]
)";
    graph::RunResult r = run(yaml);
    ASSERT_TRUE(r.ok) << r.error;
    // 64 steps of 5 ms leave the idle thread time to join even on a loaded machine.
    EXPECT_GE(num(r.values.at("x.sum")), 2) << "the loop of t ran on one thread";
    EXPECT_EQ(log.count("t"), 1);
    EXPECT_EQ(log.count("x"), 1);
}

TEST_F(Evaluation, FailureNamesTheNodeAndKeepsGoodEntries) {
    const char* yaml = R"(pipeline: bad
nodes:
  a: {type: test.const, params: {value: 4}}
  f: {type: test.fail, in: {in: a.out}}
outputs: [f.out]
)";
    graph::RunResult r = run(yaml);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("node 'f' (test.fail) failed: deliberate failure"), std::string::npos) << r.error;
    EXPECT_EQ(r.nodes.at("f").state, NodeState::Failed);
    EXPECT_TRUE(fs::exists(entryOf("a", "out") / "manifest.json"));
    EXPECT_FALSE(fs::exists(entryOf("f", "out")));
}

TEST_F(Evaluation, FileContentNotNameEntersTheKey) {
    fs::create_directories(cacheDir);
    std::ofstream(cacheDir / "n.txt") << "7";
    const char* yaml = "pipeline: f\nnodes:\n  f: {type: test.needs_file, params: {path: n.txt}}\noutputs: [f.out]\n";
    graph::RunResult r = run(yaml);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(num(r.values.at("f.out")), 7);
    graph::Hash128 before = lastKeys.at("f").node;
    std::ofstream(cacheDir / "n.txt") << "8";
    r = run(yaml);
    EXPECT_EQ(num(r.values.at("f.out")), 8);
    EXPECT_NE(lastKeys.at("f").node, before);
}

TEST_F(Evaluation, MissingFileIsAPipelineErrorBeforeAnyWork) {
    const char* yaml =
        "pipeline: f\nnodes:\n  f: {type: test.needs_file, params: {path: nowhere.txt}}\noutputs: [f.out]\n";
    try {
        run(yaml);
        FAIL() << "expected an error";
    } catch (const graph::PipelineError& e) {
        EXPECT_NE(std::string(e.what()).find("p.yaml:3:45: error: node 'f': cannot read file"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(log.total(), 0);
}

TEST(CacheKeys, AnyComponentChangesTheKeyAndNothingElseDoes) {
    graph::Registries registries;
    ComputeLog log;
    registerTestNodes(registries, log);
    auto keyOf = [&](const std::string& yaml) {
        graph::Pipeline p = graph::parsePipeline(yaml, "p.yaml", ".", registries.nodes);
        graph::FileHashes files;
        return graph::computeKeys(p, files).at("s").outputs.at("out");
    };
    std::string base =
        "pipeline: p\nnodes:\n  a: {type: test.const}\n  s: {type: test.scale, in: {in: a.out}}\noutputs: [s.out]\n";
    graph::Hash128 k = keyOf(base);
    EXPECT_EQ(keyOf(base), k);
    // Whitespace, explicit defaults and pipeline name do not matter: resolved values do.
    EXPECT_EQ(keyOf("pipeline: q\nnodes:\n  a:   {type: test.const, params: {value: 1.0}}\n  s: {type: test.scale, in: "
                    "{in: a.out}, params: {factor: 2}}\noutputs: [s.out]\n"),
              k);
    EXPECT_NE(
        keyOf("pipeline: p\nnodes:\n  a: {type: test.const, params: {value: 1.0000001}}\n  s: {type: test.scale, in: "
              "{in: a.out}}\noutputs: [s.out]\n"),
        k);
    EXPECT_NE(
        keyOf(
            "pipeline: p\nnodes:\n  a: {type: test.const}\n  s: {type: test.mul, in: {in: a.out}}\noutputs: [s.out]\n"),
        k);
}

TEST(MemoryCache, EvictsLeastRecentlyUsedByBytes) {
    graph::MemoryCache cache(3 * sizeof(Number));
    for (std::uint64_t i = 0; i < 4; ++i) cache.put({0, i}, std::make_shared<Number>(double(i)));
    EXPECT_EQ(cache.get({0, 0}), nullptr); // oldest evicted
    EXPECT_NE(cache.get({0, 1}), nullptr);
    cache.put({0, 9}, std::make_shared<Number>(9.0)); // evicts 2, since 1 was just used
    EXPECT_EQ(cache.get({0, 2}), nullptr);
    EXPECT_NE(cache.get({0, 1}), nullptr);
    EXPECT_LE(cache.bytes(), 3 * sizeof(Number));
}

} // namespace
} // namespace soma::test
