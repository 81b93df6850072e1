// clean.scan, remesh.poisson and remesh.vdb on one synthetic scan (MakeHuman body when
// ../shared/data is present, else a 30 cm sphere), each as a ratio to a plain OpenVDB
// mesh -> level set -> mesh round trip of the same truth at the same voxel, timed in this process.
#include "tests/nodes/clean/synthetic_scan.h"

#include "hw/phantoms.h"
#include "nodes/clean/scan_cleaning.h"
#include "nodes/remesh/remesh_common.h"
#include "vdb/grid_io.h"
#include "vdb/mesh_volume.h"

#include <benchmark/benchmark.h>

#include <chrono>

using namespace soma;

namespace {

struct Inputs {
    test::SyntheticScan scan;
    io::Mesh cleaned;
    double baselineSeconds = 0;
    Inputs() {
        vdb::initialize();
        io::Mesh body = test::makeHumanBody();
        bool isBody = !body.positions.empty();
        if (!isBody) body = hw::sphere(0.15, 4);
        test::ScanDefects d;
        if (!isBody) d.floor = d.cutSoles = false;
        scan = test::makeScan(body, d);
        clean::CleanOptions o;
        o.expectBody = isBody;
        cleaned = clean::cleanScan(scan.scan, o).mesh;
        baselineSeconds = 1e30;
        for (int i = 0; i < 3; ++i) {
            auto t0 = std::chrono::steady_clock::now();
            roundTrip();
            baselineSeconds =
                std::min(baselineSeconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
    }
    void roundTrip() const {
        auto grid = vdb::meshToSignedDistance(vdb::toSoup(scan.truth), 0.004, 3);
        benchmark::DoNotOptimize(vdb::signedDistanceToMesh(*grid, 0, 0));
    }
};

const Inputs& inputs() {
    static Inputs in;
    return in;
}

void ratio(benchmark::State& state, double seconds) {
    state.counters["x_roundtrip"] = seconds / double(state.iterations()) / inputs().baselineSeconds;
}

template <typename Fn>
void run(benchmark::State& state, Fn&& fn) {
    double total = 0;
    for (auto _ : state) {
        auto t0 = std::chrono::steady_clock::now();
        fn();
        total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    ratio(state, total);
}

void BM_BaselineRoundTrip(benchmark::State& state) {
    run(state, [] { inputs().roundTrip(); });
}
void BM_CleanScan(benchmark::State& state) {
    clean::CleanOptions o;
    o.expectBody = false;
    run(state, [&] { benchmark::DoNotOptimize(clean::cleanScan(inputs().scan.scan, o)); });
}
void BM_RemeshPoisson(benchmark::State& state) {
    run(state,
        [] { benchmark::DoNotOptimize(remesh::remeshPoisson(inputs().cleaned, remesh::PoissonRemeshOptions{})); });
}
void BM_RemeshVdb(benchmark::State& state) {
    run(state, [] { benchmark::DoNotOptimize(remesh::remeshVdb(inputs().cleaned, remesh::VdbRemeshOptions{})); });
}

} // namespace

BENCHMARK(BM_BaselineRoundTrip)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_CleanScan)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RemeshPoisson)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_RemeshVdb)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_MAIN();
