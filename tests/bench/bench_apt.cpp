// MAPT of a ~50k-triangle sphere at 10 radii, against the floor (projection and splatting
// only, no kernel sum) and against one thread, measured in the same process.
#include "hw/phantoms.h"
#include "vdb/area_projection.h"
#include "vdb/grid_io.h"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>

using namespace soma;

namespace {

struct Scene {
    vdb::SurfaceSamples samples;
    std::size_t triangles = 0;
    double s = 0; ///< the thesis's reference length
};

/// A unit UV sphere (a capsule of length 0) of about 50k triangles.
const Scene& scene(double spacing) {
    static std::map<double, Scene> scenes;
    auto it = scenes.find(spacing);
    if (it != scenes.end()) return it->second;
    vdb::initialize();
    io::Mesh mesh = hw::capsule(1.0, 0.0, 224);
    std::vector<openvdb::Vec3s> points;
    for (const auto& p : mesh.positions) points.emplace_back(p[0], p[1], p[2]);
    std::vector<openvdb::Vec3I> tris;
    for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
    Scene sc;
    sc.triangles = tris.size();
    sc.samples = vdb::sampleTriangleMesh(points, tris, spacing);
    sc.s = vdb::referenceLength(sc.samples.totalArea());
    return scenes.emplace(spacing, std::move(sc)).first->second;
}

/// Voxel = s / divisor; radii s, 2s, ..., 10s (the thesis's defaults when divisor is 1).
struct Setup {
    const Scene* scene;
    vdb::AreaProjectionSettings settings;
    std::vector<double> radii;
};

Setup setup(int divisor, vdb::ProjectionKernel kernel = vdb::ProjectionKernel::Sphere) {
    double s = std::sqrt(4 * M_PI / (80 * M_PI)); // of the unit sphere
    Setup su;
    su.settings.voxelSize = s / divisor;
    su.settings.kernel = kernel;
    su.scene = &scene(su.settings.voxelSize / 2);
    su.radii = vdb::thesisRadii(s, 10);
    return su;
}

double floorSeconds(const Setup& su) {
    auto start = std::chrono::steady_clock::now();
    for (double r : su.radii) benchmark::DoNotOptimize(vdb::projectArea(su.scene->samples, r, su.settings.voxelSize, su.settings.side));
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void report(benchmark::State& state, const Setup& su, const vdb::MultiscaleAreaProjection<openvdb::FloatGrid>& result,
            double seconds, double floor) {
    std::size_t active = 0;
    for (const auto& g : result.scales) active += g->activeVoxelCount();
    state.counters["triangles"] = double(su.scene->triangles);
    state.counters["samples"] = double(su.scene->samples.size());
    state.counters["active_per_scale"] = double(active) / su.radii.size();
    state.counters["floor_s"] = floor;
    state.counters["x_floor"] = seconds / floor;
}

void BM_Mapt10Radii(benchmark::State& state) {
    Setup su = setup(int(state.range(0)), state.range(1) ? vdb::ProjectionKernel::Gaussian : vdb::ProjectionKernel::Sphere);
    double floor = floorSeconds(su);
    vdb::MultiscaleAreaProjection<openvdb::FloatGrid> result;
    double seconds = 0;
    for (auto _ : state) {
        auto start = std::chrono::steady_clock::now();
        result = vdb::multiscaleAreaProjection(su.scene->samples, su.radii, su.settings, true);
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    report(state, su, result, seconds, floor);
}

void BM_Mapt10RadiiOneThread(benchmark::State& state) {
    Setup su = setup(int(state.range(0)));
    tbb::task_arena one(1);
    double floor = 0;
    one.execute([&] { floor = floorSeconds(su); });
    vdb::MultiscaleAreaProjection<openvdb::FloatGrid> result;
    double seconds = 0;
    for (auto _ : state) {
        auto start = std::chrono::steady_clock::now();
        one.execute([&] { result = vdb::multiscaleAreaProjection(su.scene->samples, su.radii, su.settings, true); });
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    report(state, su, result, seconds, floor);
}

void BM_SplatOnly10Radii(benchmark::State& state) {
    Setup su = setup(int(state.range(0)));
    for (auto _ : state)
        for (double r : su.radii) benchmark::DoNotOptimize(vdb::projectArea(su.scene->samples, r, su.settings.voxelSize, su.settings.side));
    state.counters["samples"] = double(su.scene->samples.size());
}

} // namespace

// Arguments: voxel = s / divisor; kernel (0 sphere, 1 Gaussian).
BENCHMARK(BM_SplatOnly10Radii)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Mapt10Radii)->Args({1, 0})->Args({4, 0})->Args({4, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Mapt10RadiiOneThread)->Args({4})->Unit(benchmark::kMillisecond)->UseRealTime();
