// Grid smoothing (cass.extract's first step): vdb::filterGrid's box passes against
// OpenVDB's tools::Filter on the same MAPT grid, in one process. Both give the same values to the
// bit (test Filter.BoxAndGaussianAreBitForBitOpenVdbsToolsFilter); the counter `ours_x_openvdb`
// is our time over theirs.
#include "hw/subjects/body.h"
#include "vdb/area_projection.h"
#include "vdb/filter.h"

#include <benchmark/benchmark.h>
#include <openvdb/tools/Filter.h>
#include <openvdb/tools/Morphology.h>

#include <chrono>
#include <functional>

namespace {

using namespace soma;

/// The MAPT at R = 10 cm of the default job's built-in body (its watertight source surface),
/// on the salient-points pipeline's 1 cm grid.
const openvdb::FloatGrid& bodyMapt() {
    static openvdb::FloatGrid::Ptr grid = [] {
        openvdb::initialize();
        hw::Subject subject = hw::makeBodySubject(hw::bodyPreset("female-obese"), hw::posePreset("arms-relaxed"));
        vdb::AreaProjectionSettings settings;
        settings.voxelSize = 0.01;
        return vdb::areaProjection(vdb::sampleTriangleMesh(subject.mesh, settings.voxelSize / 2), 0.10, settings);
    }();
    return *grid;
}

double seconds(const std::function<void()>& run) {
    const auto start = std::chrono::steady_clock::now();
    run();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Argument: 0 mean, 1 Gaussian; width 1 voxel (cass.extract's default smoothing).
void BM_BodyMaptSmoothing(benchmark::State& state) {
    const openvdb::FloatGrid& mapt = bodyMapt();
    const vdb::FilterKind kind = state.range(0) == 0 ? vdb::FilterKind::Mean : vdb::FilterKind::Gaussian;
    // What filterGrid does before its passes: a copy, dilated by the width.
    auto dilatedCopy = [&] {
        openvdb::FloatGrid::Ptr copy = mapt.deepCopy();
        openvdb::tools::dilateActiveValues(copy->tree(), 1, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                           openvdb::tools::EXPAND_TILES);
        return copy;
    };
    double ours = 0, theirs = 0, dilation = 0;
    for (auto _ : state) {
        theirs += seconds([&] {
            openvdb::FloatGrid::Ptr copy = dilatedCopy();
            openvdb::tools::Filter<openvdb::FloatGrid> filter(*copy);
            filter.setGrainSize(1);
            kind == vdb::FilterKind::Mean ? filter.mean(1) : filter.gaussian(1);
            benchmark::DoNotOptimize(copy);
        });
        ours += seconds([&] { benchmark::DoNotOptimize(vdb::filterGrid(mapt, kind, 1, 1)); });
        dilation += seconds([&] { benchmark::DoNotOptimize(dilatedCopy()); });
    }
    // Both start with the same copy and dilation; the passes alone are what differs.
    state.counters["passes_ours_x_openvdb"] = (ours - dilation) / (theirs - dilation);
    state.counters["active_voxels"] = double(mapt.activeVoxelCount());
    state.counters["openvdb_s"] = theirs / double(state.iterations());
    state.counters["ours_s"] = ours / double(state.iterations());
    state.counters["ours_x_openvdb"] = ours / theirs;
}

BENCHMARK(BM_BodyMaptSmoothing)->Arg(0)->Arg(1)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
