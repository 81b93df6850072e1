// Virtual scan of the default subject, and binary PLY throughput against `cat file > /dev/null`
// on the same file in the same run (the ratio is what to compare across machines).
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "io/mesh_io.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

using namespace soma;

namespace {

hw::Subject& defaultSubject() {
    static hw::Subject s = hw::makeBodySubject(hw::bodyPreset("female-obese"), hw::posePreset("arms-relaxed"));
    return s;
}

const std::string& scanFile() {
    static std::string path = [] {
        std::string p = (std::filesystem::temp_directory_path() / "soma_bench_scan.ply").string();
        io::writeMesh(p, hw::scanSubject(defaultSubject(), {}, 7).mesh);
        return p;
    }();
    return path;
}

double fileMegabytes() { return std::filesystem::file_size(scanFile()) / 1e6; }

void BM_BuiltinSubject(benchmark::State& state) {
    for (auto _ : state)
        benchmark::DoNotOptimize(hw::makeBodySubject(hw::bodyPreset("female-obese"), hw::posePreset("arms-relaxed")));
}

void BM_VirtualScanDefault(benchmark::State& state) {
    hw::Subject& s = defaultSubject();
    std::size_t points = 0;
    for (auto _ : state) points = hw::scanSubject(s, {}, 7).mesh.vertexCount();
    state.counters["points"] = double(points);
}

void BM_CatToDevNull(benchmark::State& state) {
    std::string command = "cat '" + scanFile() + "' > /dev/null";
    for (auto _ : state)
        if (std::system(command.c_str()) != 0) state.SkipWithError("cat failed");
    state.counters["MB/s"] = benchmark::Counter(fileMegabytes(), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_PlyRead(benchmark::State& state) {
    const std::string& path = scanFile(); // scanned before the clock starts
    for (auto _ : state) benchmark::DoNotOptimize(io::readMesh(path));
    state.counters["MB/s"] = benchmark::Counter(fileMegabytes(), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_PlyWrite(benchmark::State& state) {
    io::Mesh m = io::readMesh(scanFile());
    std::string out = scanFile() + ".out.ply";
    for (auto _ : state) io::writeMesh(out, m);
    state.counters["MB/s"] = benchmark::Counter(fileMegabytes(), benchmark::Counter::kIsIterationInvariantRate);
}

} // namespace

BENCHMARK(BM_BuiltinSubject)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();
BENCHMARK(BM_VirtualScanDefault)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();
// Repeated, and compared by median: a read's time is mostly first touches of fresh pages, whose
// cost on this shared machine swings by 3x between runs.
BENCHMARK(BM_CatToDevNull)->Unit(benchmark::kMillisecond)->Iterations(10)->Repetitions(5)->UseRealTime();
BENCHMARK(BM_PlyRead)->Unit(benchmark::kMillisecond)->Iterations(5)->Repetitions(5)->UseRealTime();
BENCHMARK(BM_PlyWrite)->Unit(benchmark::kMillisecond)->Iterations(5)->Repetitions(5)->UseRealTime();
BENCHMARK_MAIN();
