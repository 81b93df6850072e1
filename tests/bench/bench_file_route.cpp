// The whole file route (pipelines/anthropometry_file.yaml: read, clean, Poisson remesh, segment,
// measure, QC page) on scanner-like exports of the built-in body, cold (an empty cache each run),
// at about 55k and 1M vertices; the speed goals are 10 s and 60 s on the 2-core machine.
// The baseline in the same run is reading the same file (acquire.file alone), and, where
// `meshlabserver` is installed (meshlab, xvfb), MeshLab's screened Poisson on the same file.
// Run the Release build:  build/release/tests/bench/bench_file_route
#include "graph/evaluator.h"
#include "hw/scanner/scan_export.h"
#include "io/mesh_io.h"
#include "nodes/register.h"
#include "nodes/values/mesh_value.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using namespace soma;

namespace {

const fs::path kWork = fs::temp_directory_path() / "soma-bench-file-route";

graph::Registries& registries() {
    static graph::Registries r = [] {
        graph::Registries made;
        nodes::registerAll(made);
        return made;
    }();
    return r;
}

graph::RunResult run(const graph::Pipeline& pipeline, const fs::path& cache) {
    graph::DiskCache disk(cache);
    graph::MemoryCache memory(std::size_t(4) << 30);
    graph::FileHashes files(cache / "files.json");
    graph::Evaluator evaluator(pipeline, registries().values, &disk, &memory, files);
    graph::RunResult result = evaluator.run({});
    if (!result.ok) throw std::runtime_error(result.error);
    return result;
}

// An export of the built-in body's closed surface at `voxel` (m): holes, patches with gaps along
// their seams, a third wound inward, no normals, millimetres with y up. Returns the file.
fs::path exportFile(double voxel, const std::string& name) {
    const fs::path file = kWork / (name + ".obj");
    if (fs::exists(file)) return file;
    fs::create_directories(kWork);
    graph::Pipeline source = graph::parsePipeline(
        "pipeline: source\nnodes:\n  scan: {type: acquire.virtual, params: {voxel: " + std::to_string(voxel) +
            ", resolution: 120}}\noutputs: [scan.truth]\n",
        "source.yaml", kWork, registries().nodes);
    graph::RunResult made = run(source, kWork / ("source-cache-" + name));
    const io::Mesh& truth = static_cast<const nodes::MeshValue&>(*made.values.at("scan.truth")).mesh();
    hw::ExportDefects defects;
    defects.holes = 8, defects.holeRadiusMax = 0.08, defects.patches = 8, defects.flippedShare = 0.3,
    defects.seamGaps = true;
    io::Mesh exported = hw::exportScan(truth, defects, 5).mesh;
    std::printf("%s: %zu vertices, %zu triangles\n", file.filename().c_str(), exported.vertexCount(),
                exported.triangleCount());
    io::Mesh written = hw::toFileFrame(std::move(exported), io::UpAxis::Y, io::LengthUnit::Millimetre);
    io::writeMesh(file.string(), written);
    io::writeMesh(fs::path(file).replace_extension(".ply").string(),
                  written); // MeshLab 2020.09's OBJ reader asserts on it
    return file;
}

graph::Pipeline fileRoute(const fs::path& file, bool readOnly) {
    std::vector<graph::Override> sets = {graph::Override::parse("scan=" + file.string())};
    graph::Pipeline p =
        graph::loadPipeline(fs::path(SOMA_PIPELINES) / "anthropometry_file.yaml", registries().nodes, sets);
    if (readOnly) p.outputs = {{"scan", "mesh", {}}};
    return p;
}

// state.range(0): body voxel in tenths of a millimetre (the export's size follows).
void coldRun(benchmark::State& state, bool readOnly) {
    const double voxel = state.range(0) * 1e-4;
    const fs::path file = exportFile(voxel, "export_" + std::to_string(state.range(0)));
    graph::Pipeline pipeline = fileRoute(file, readOnly);
    for (auto _ : state) {
        state.PauseTiming();
        fs::remove_all(kWork / "cold");
        state.ResumeTiming();
        benchmark::DoNotOptimize(run(pipeline, kWork / "cold"));
    }
    io::ReadOptions read;
    read.units = io::LengthUnit::Millimetre;
    read.up = io::UpAxis::Y;
    state.counters["vertices"] = double(io::readMesh(file.string(), read).vertexCount());
}

void BM_ReadExport(benchmark::State& state) { coldRun(state, true); }
void BM_FileRoute(benchmark::State& state) { coldRun(state, false); }

// MeshLab 2020.09's screened Poisson (depth 10) on the same export as a process, after its normal
// estimation (the export has none), as a user of MeshLab would; skipped where meshlabserver is not
// installed. A reference for time only: it neither cleans nor checks what it makes.
void BM_MeshLabScreenedPoisson(benchmark::State& state) {
    if (std::system("command -v meshlabserver >/dev/null 2>&1 && command -v xvfb-run >/dev/null 2>&1") != 0) {
        state.SkipWithError("meshlabserver or xvfb-run not installed (apt-get install meshlab xvfb)");
        return;
    }
    const fs::path file = exportFile(state.range(0) * 1e-4, "export_" + std::to_string(state.range(0)));
    const fs::path script = kWork / "screened.mlx";
    std::ifstream filter(fs::path(SOMA_PIPELINES).parent_path() / "tests" / "bench" / "screened_poisson_filter.mlx");
    if (!filter) {
        state.SkipWithError("tests/bench/screened_poisson_filter.mlx not found beside the pipelines");
        return;
    }
    std::stringstream poisson;
    poisson << filter.rdbuf();
    std::ofstream(script) << R"(<!DOCTYPE FilterScript>
<FilterScript>
 <filter name="Compute normals for point sets">
  <Param type="RichInt" name="K" value="10"/>
  <Param type="RichInt" name="smoothIter" value="0"/>
  <Param type="RichBool" name="flipFlag" value="false"/>
  <Param type="RichPoint3f" name="viewPos" x="0" y="0" z="0"/>
 </filter>
)" << poisson.str() << "</FilterScript>\n";
    const std::string cmd = "xvfb-run -a meshlabserver -i '" + fs::path(file).replace_extension(".ply").string() +
                            "' -o '" + (kWork / "meshlab.ply").string() + "' -s '" + script.string() +
                            "' >/dev/null 2>&1";
    for (auto _ : state)
        if (std::system(cmd.c_str()) != 0) state.SkipWithError("meshlabserver failed");
}

// Body voxel 6.5 mm: about 55k vertices after the export's holes; 1.5 mm: about 1M (4 mm gave 145k).
BENCHMARK(BM_ReadExport)->Arg(65)->Arg(15)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_FileRoute)->Arg(65)->Arg(15)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_MeshLabScreenedPoisson)->Arg(65)->Arg(15)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

/// Collects real times by name so main can print each route's ratio to reading its file.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs) seconds[r.benchmark_name()] = r.GetAdjustedRealTime();
        ConsoleReporter::ReportRuns(runs);
    }
    std::map<std::string, double> seconds;
};

} // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    for (const char* arg : {"65", "15"}) {
        const std::string route = std::string("BM_FileRoute/") + arg + "/iterations:1/real_time";
        const std::string read = std::string("BM_ReadExport/") + arg + "/iterations:1/real_time";
        const std::string meshlab = std::string("BM_MeshLabScreenedPoisson/") + arg + "/iterations:1/real_time";
        if (reporter.seconds.count(route) && reporter.seconds.count(read))
            std::printf("voxel %s (0.1 mm): the whole route takes %.1f x reading its file", arg,
                        reporter.seconds[route] / reporter.seconds[read]);
        if (reporter.seconds.count(route) && reporter.seconds.count(meshlab) && reporter.seconds[meshlab] > 0)
            std::printf(", %.2f x MeshLab's screened Poisson alone",
                        reporter.seconds[route] / reporter.seconds[meshlab]);
        std::printf("\n");
    }
    benchmark::Shutdown();
    return 0;
}
