// Fast-marching throughput (active voxels per second) against OpenVDB's tools::FastSweeping
// (sdfToSdf) on the same active set: the narrow band of a sphere level set, both sides.
// FastSweeping solves |grad T| = 1 only; fast marching solves it with a speed map (here 1), from
// the band's interface voxels, first and second order. Ratios come from the same process.
#include "vdb/fast_marching.h"

#include <benchmark/benchmark.h>

#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/LevelSetSphere.h>

namespace {

using namespace soma;

/// A sphere level set of radius 0.5 m with a wide band (both sides), voxel `h`.
openvdb::FloatGrid::Ptr band(double h, float halfWidthVoxels) {
    openvdb::initialize();
    return openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(0.5f, openvdb::Vec3f(0.f), static_cast<float>(h),
                                                                    halfWidthVoxels);
}

struct Problem {
    openvdb::FloatGrid::Ptr sdf, speed;
    vdb::FastMarchingSeeds seeds;
};

Problem problem(double h, float halfWidth) {
    Problem p;
    p.sdf = band(h, halfWidth);
    p.speed = openvdb::FloatGrid::create(0.f);
    p.speed->setTransform(p.sdf->transform().copy());
    p.speed->tree().topologyUnion(p.sdf->tree());
    for (auto it = p.speed->beginValueOn(); it; ++it) it.setValue(1.f);
    auto region = openvdb::MaskGrid::create();
    for (auto it = p.sdf->cbeginValueOn(); it; ++it)
        if (std::abs(*it) < 0.5 * h) region->tree().setValueOn(it.getCoord()); // the interface voxels
    p.seeds.region = region;
    return p;
}

void BM_FastMarching(benchmark::State& state) {
    const double h = 0.5 / state.range(0);
    Problem p = problem(h, 10.f);
    vdb::FastMarchingSettings s;
    s.order = state.range(1) == 1 ? vdb::FastMarchingOrder::First : vdb::FastMarchingOrder::Second;
    for (auto _ : state) {
        auto time = vdb::fastMarching(*p.speed, p.seeds, s);
        benchmark::DoNotOptimize(time);
    }
    state.counters["voxels"] = static_cast<double>(p.speed->activeVoxelCount());
    state.counters["voxels/s"] = benchmark::Counter(static_cast<double>(p.speed->activeVoxelCount()),
                                                    benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FastMarching)
    ->ArgsProduct({{50, 100}, {1, 2}})
    ->ArgNames({"voxels_per_radius", "order"})
    ->Unit(benchmark::kMillisecond);

void BM_FastSweepingSdfToSdf(benchmark::State& state) {
    const double h = 0.5 / state.range(0);
    auto sdf = band(h, 10.f);
    for (auto _ : state) {
        auto out = openvdb::tools::sdfToSdf(*sdf, 0.f, 1);
        benchmark::DoNotOptimize(out);
    }
    state.counters["voxels"] = static_cast<double>(sdf->activeVoxelCount());
    state.counters["voxels/s"] =
        benchmark::Counter(static_cast<double>(sdf->activeVoxelCount()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FastSweepingSdfToSdf)->Arg(50)->Arg(100)->ArgName("voxels_per_radius")->Unit(benchmark::kMillisecond);

/// A point source in a dense box: the RSG's workload (one march per CASS point).
void BM_FastMarchingPointSeedBox(benchmark::State& state) {
    openvdb::initialize();
    const int n = static_cast<int>(state.range(0));
    auto speed = openvdb::FloatGrid::create(0.f);
    speed->setTransform(openvdb::math::Transform::createLinearTransform(0.01));
    speed->tree().fill(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(n - 1)), 1.f, true);
    vdb::FastMarchingSeeds seeds;
    seeds.points = {openvdb::Vec3d(0.005 * n)};
    for (auto _ : state) benchmark::DoNotOptimize(vdb::fastMarching(*speed, seeds));
    state.counters["voxels/s"] = benchmark::Counter(double(n) * n * n, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FastMarchingPointSeedBox)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);

} // namespace
