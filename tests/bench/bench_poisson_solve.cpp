// remesh.poisson's parallel conjugate-gradient solve against Eigen's serial
// ConjugateGradient, the iteration CGAL's default Poisson solver runs, on the same system: the
// built-in default subject's surface points with their normals. Both solvers get the same bounds
// (1000 iterations, relative residual 1e-6); the time reported is the linear solve alone
// (manual time), since CGAL's Delaunay refinement before it is the same for both. Compare the two
// lines of one run (the machine is shared); Release build; not in ctest.
//   bench_poisson_solve [--benchmark_repetitions=3]
#include "hw/subjects/body.h"
#include "nodes/remesh/cgal_tools.h"
#include "vdb/grid_io.h"

#include <benchmark/benchmark.h>

#include <tbb/global_control.h>
#include <tbb/info.h>

using namespace soma;

namespace {

const remesh::OrientedPoints& bodyPoints() {
    static const remesh::OrientedPoints points = [] {
        vdb::initialize();
        hw::BodyMeshOptions options;
        options.voxel = 0.004;
        hw::Subject s = hw::makeBodySubject(hw::bodyPreset("female-obese"), hw::posePreset("arms-relaxed"), options);
        return remesh::OrientedPoints{s.mesh.positions, s.mesh.normals};
    }();
    return points;
}

void solve(benchmark::State& state, bool parallel, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    remesh::PoissonOptions options;
    options.parallelSolve = parallel;
    std::size_t iterations = 0, unknowns = 0;
    for (auto _ : state) {
        remesh::PoissonFunction f(bodyPoints(), options);
        state.SetIterationTime(f.solverSeconds());
        iterations = f.solverIterations(), unknowns = f.delaunayVertices();
    }
    state.counters["cg_iterations"] = double(iterations);
    state.counters["unknowns"] = double(unknowns);
    state.counters["points"] = double(bodyPoints().points.size());
}

void BM_EigenSerialCg(benchmark::State& state) { solve(state, false, 1); }
void BM_ParallelCg_1thread(benchmark::State& state) { solve(state, true, 1); }
void BM_ParallelCg_allThreads(benchmark::State& state) { solve(state, true, int(tbb::info::default_concurrency())); }

} // namespace

BENCHMARK(BM_EigenSerialCg)->UseManualTime()->Iterations(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParallelCg_1thread)->UseManualTime()->Iterations(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParallelCg_allThreads)->UseManualTime()->Iterations(2)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
