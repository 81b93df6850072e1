// Cold versus warm runs of mesh -> level set -> mesh on a ~300k-triangle mesh, and the cost of
// loading and keying a synthetic 1,000-node pipeline. Ratios are printed against the cold run
// of the same process, since absolute times on a shared machine are noise.
#include "tests/graph/test_nodes.h"

#include "graph/evaluator.h"
#include "hw/phantoms.h"
#include "io/mesh_io.h"
#include "nodes/register.h"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using namespace soma;

namespace {

const fs::path kWork = fs::temp_directory_path() / "soma-bench-pipeline";

struct Fixture {
    graph::Registries registries;
    graph::Pipeline pipeline;
    Fixture() {
        nodes::registerAll(registries);
        fs::create_directories(kWork);
        io::Mesh sphere = hw::sphere(0.15, 7); // 327,680 triangles
        io::writeMesh((kWork / "input.ply").string(), sphere);
        pipeline = graph::parsePipeline(R"(pipeline: bench
nodes:
  scan:    {type: io.read_mesh, params: {path: input.ply}}
  sdf:     {type: vdb.mesh_to_sdf, in: {mesh: scan.mesh}, params: {voxel: 0.002}}
  smooth:  {type: vdb.filter, in: {grid: sdf.sdf}}
  surface: {type: vdb.sdf_to_mesh, in: {sdf: smooth.grid}}
outputs: [smooth.grid, surface.mesh]
)",
                                        "bench.yaml", kWork, registries.nodes);
    }
    // A run as a new process sees it: fresh memory cache and file-hash memo, same disk cache.
    graph::RunResult run(const fs::path& cache) {
        graph::DiskCache disk(cache);
        graph::MemoryCache memory(std::size_t(2) << 30);
        graph::FileHashes files(cache / "files.json");
        graph::Evaluator evaluator(pipeline, registries.values, &disk, &memory, files);
        files.save();
        graph::RunResult result = evaluator.run({});
        if (!result.ok) throw std::runtime_error(result.error);
        return result;
    }
};

Fixture& fixture() {
    static Fixture f;
    return f;
}

void BM_ColdRun(benchmark::State& state) {
    for (auto _ : state) {
        state.PauseTiming();
        fs::remove_all(kWork / "cold");
        state.ResumeTiming();
        benchmark::DoNotOptimize(fixture().run(kWork / "cold"));
    }
}

void BM_WarmRun(benchmark::State& state) {
    fixture().run(kWork / "warm"); // fill the cache once
    for (auto _ : state) {
        graph::RunResult r = fixture().run(kWork / "warm");
        if (r.count(graph::NodeState::Computed) != 0) state.SkipWithError("warm run computed something");
    }
}

// A random DAG of 1,000 nodes: each adds two earlier nodes' outputs.
std::string syntheticPipeline(int nodes) {
    std::mt19937 random(42);
    std::ostringstream yaml;
    yaml << "pipeline: synthetic\nnodes:\n  n0: {type: test.const, params: {value: 1}}\n";
    for (int i = 1; i < nodes; ++i) {
        std::uniform_int_distribution<int> pick(0, i - 1);
        yaml << "  n" << i << ": {type: test.add, in: {a: n" << pick(random) << ".out, b: n" << pick(random)
             << ".out}, params: {offset: " << i << "}}\n";
    }
    yaml << "outputs: [n" << nodes - 1 << ".sum]\n";
    // test.add's output port is `sum`, test.const's is `out`: only n0 has `out`.
    std::string text = yaml.str();
    for (std::size_t at = text.find(".out"); at != std::string::npos; at = text.find(".out", at + 1))
        if (text.compare(at - 3, 3, " n0") != 0 && text.compare(at - 2, 2, "n0") != 0) text.replace(at, 4, ".sum");
    return text;
}

struct Synthetic {
    graph::Registries registries;
    test::ComputeLog log;
    std::string yaml = syntheticPipeline(1000);
    Synthetic() { test::registerTestNodes(registries, log); }
};

void BM_LoadAndValidate1000Nodes(benchmark::State& state) {
    Synthetic s;
    for (auto _ : state) benchmark::DoNotOptimize(graph::parsePipeline(s.yaml, "s.yaml", ".", s.registries.nodes));
}

void BM_Keys1000Nodes(benchmark::State& state) {
    Synthetic s;
    graph::Pipeline p = graph::parsePipeline(s.yaml, "s.yaml", ".", s.registries.nodes);
    for (auto _ : state) {
        graph::FileHashes files;
        benchmark::DoNotOptimize(graph::computeKeys(p, files));
    }
}

/// Collects real times by benchmark name so main can print ratios.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    RatioReporter() : ConsoleReporter(OO_Tabular) {}
    std::map<std::string, double> seconds;
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs)
            seconds[r.benchmark_name()] = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
        ConsoleReporter::ReportRuns(runs);
    }
};

} // namespace

BENCHMARK(BM_ColdRun)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_WarmRun)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_LoadAndValidate1000Nodes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Keys1000Nodes)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    auto& s = reporter.seconds;
    if (s.count("BM_ColdRun/iterations:3/real_time") && s.count("BM_WarmRun/iterations:5/real_time")) {
        double cold = s["BM_ColdRun/iterations:3/real_time"], warm = s["BM_WarmRun/iterations:5/real_time"];
        std::printf("\ncold %.3f s, warm %.3f s: warm / cold = %.2f%% (goal < 2%%)\n", cold, warm, 100 * warm / cold);
    }
    fs::remove_all(kWork);
    benchmark::Shutdown();
}
