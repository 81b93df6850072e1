// Fast marching against Euclidean distance, and minimal paths against a tube's axis.
#include "vdb/fast_marching.h"

#include "tests/vdb/vdb_test_util.h"

#include <gtest/gtest.h>

#include <openvdb/openvdb.h>

#include <cmath>
#include <functional>

namespace soma::vdb {
namespace {

using cass::test::denseField; // speed f(world) on a dense box
using cass::test::distanceToSegment;
using openvdb::Coord;
using openvdb::Vec3d;

struct DistanceError {
    double max = 0.0, mean = 0.0; // voxels
    double maxWithin15 = 0.0;     // voxels, over points at most 15 voxels from the seed
    double maxRelative = 0.0;     // error / distance, beyond 3 voxels
    Coord worst;
};

DistanceError compareToEuclidean(const openvdb::FloatGrid& time, const Vec3d& seed, double h) {
    DistanceError e;
    std::size_t count = 0;
    for (auto it = time.cbeginValueOn(); it; ++it) {
        const double exact = (time.transform().indexToWorld(it.getCoord()) - seed).length();
        const double err = std::abs(*it - exact) / h;
        if (err > e.max) e.worst = it.getCoord();
        e.max = std::max(e.max, err);
        if (exact <= 15 * h) e.maxWithin15 = std::max(e.maxWithin15, err);
        if (exact > 3 * h) e.maxRelative = std::max(e.maxRelative, err * h / exact);
        e.mean += err;
        ++count;
    }
    e.mean /= std::max<std::size_t>(count, 1);
    return e;
}

TEST(FastMarching, UnitSpeedMatchesEuclideanDistance) {
    const double h = 0.01;
    const int n = 40; // the far corner is 34 voxels from the seed
    auto speed = denseField(n, h, [](const Vec3d&) { return 1.0; });
    const Vec3d seed(0.2032, 0.1971, 0.2113); // near the middle, off the voxel centres on purpose
    FastMarchingSeeds seeds;
    seeds.points = {seed};
    for (auto order : {FastMarchingOrder::First, FastMarchingOrder::Second}) {
        FastMarchingSettings settings; // exact start within 3 voxels of the seed (the default)
        settings.order = order;
        auto time = fastMarching(*speed, seeds, settings);
        EXPECT_EQ(time->activeVoxelCount(), static_cast<openvdb::Index64>(n) * n * n);
        const DistanceError e = compareToEuclidean(*time, seed, h);
        std::printf("order %d: max error %.4f voxels at (%d %d %d), %.4f within 15 voxels, mean %.4f voxels, "
                    "max relative %.2f%% (box of %d^3)\n",
                    static_cast<int>(order), e.max, e.worst.x(), e.worst.y(), e.worst.z(), e.maxWithin15, e.mean,
                    100 * e.maxRelative, n);
        if (order == FastMarchingOrder::First) {
            // First order drifts slowly with distance (its error grows like log r).
            EXPECT_LT(e.maxWithin15, 1.0);
            EXPECT_LT(e.max, 1.5);
            EXPECT_LT(e.maxRelative, 0.1);
        } else {
            EXPECT_LT(e.max, 0.25);
            EXPECT_LT(e.mean, 0.1);
        }
    }
}

TEST(FastMarching, SpeedScalesTimeAndWallsBlock) {
    const double h = 0.02;
    auto speed =
        denseField(24, h, [](const Vec3d& p) { return p.x() > 0.2 && p.x() < 0.26 && p.y() < 0.36 ? 0.0 : 2.0; });
    FastMarchingSeeds seeds;
    seeds.points = {Vec3d(0.1, 0.1, 0.2)};
    auto time = fastMarching(*speed, seeds);
    // Speed 2: time is half the distance on the seed's side of the wall.
    const Vec3d near(0.1, 0.3, 0.2);
    EXPECT_NEAR(time->tree().getValue(Coord(5, 15, 10)), 0.5 * (near - seeds.points[0]).length(), 0.05 * h);
    // Behind the wall (x in 0.2..0.26, y < 0.36) the front goes around it, over y = 0.36.
    const Vec3d behind(0.34, 0.1, 0.2);
    const double around =
        (Vec3d(0.2, 0.37, 0.2) - seeds.points[0]).length() + 0.06 + (behind - Vec3d(0.26, 0.37, 0.2)).length();
    const double t = time->tree().getValue(Coord(17, 5, 10));
    EXPECT_GT(t, 0.5 * (behind - seeds.points[0]).length() * 1.5);
    EXPECT_NEAR(t, 0.5 * around, 0.5 * 2 * h);
    // Wall voxels are never reached.
    EXPECT_FALSE(time->tree().isValueOn(Coord(11, 5, 10)));
    EXPECT_TRUE(std::isinf(time->tree().getValue(Coord(11, 5, 10))));
}

TEST(FastMarching, RegionSeedsAndStopPoints) {
    const double h = 0.01;
    auto speed = denseField(32, h, [](const Vec3d&) { return 1.0; });
    auto region = openvdb::MaskGrid::create();
    region->tree().setValueOn(Coord(0, 0, 0));
    for (int j = 0; j < 32; ++j)
        for (int k = 0; k < 32; ++k) region->tree().setValueOn(Coord(0, j, k)); // the plane x = 0
    FastMarchingSeeds seeds;
    seeds.region = region;
    auto time = fastMarching(*speed, seeds);
    double maxErr = 0.0;
    for (auto it = time->cbeginValueOn(); it; ++it) maxErr = std::max(maxErr, std::abs(*it - it.getCoord().x() * h));
    EXPECT_LT(maxErr, 1e-6); // a plane wave is exact at either order

    FastMarchingSettings settings;
    settings.stopPoints = {Vec3d(0.1, 0.1, 0.1)};
    auto partial = fastMarching(*speed, seeds, settings);
    EXPECT_TRUE(partial->tree().isValueOn(Coord(10, 10, 10)));
    EXPECT_FALSE(partial->tree().isValueOn(Coord(20, 10, 10)));
    EXPECT_LT(partial->activeVoxelCount(), time->activeVoxelCount() / 2);
}

TEST(FastMarching, InterrupterStops) {
    struct StopAtOnce : openvdb::util::NullInterrupter {
        bool wasInterrupted(int) override { return true; }
    } stopper;
    auto speed = denseField(40, 0.01, [](const Vec3d&) { return 1.0; });
    FastMarchingSeeds seeds;
    seeds.points = {Vec3d(0.2, 0.2, 0.2)};
    EXPECT_THROW(fastMarching(*speed, seeds, {}, &stopper), Interrupted);
    seeds.points = {Vec3d(5, 5, 5)};
    EXPECT_THROW(fastMarching(*speed, seeds), std::invalid_argument);
}

struct TracedPath {
    MinimalPath path;
    double worstOffAxis = 0.0; ///< m: the farthest a path point lies from the axis
};

/// Marches from `start` over `speed`, traces the minimal path back from `end`, and measures it
/// against the axis (`offAxis`: a point's distance from it).
TracedPath traceAlongAxis(const openvdb::FloatGrid& speed, const Vec3d& start, const Vec3d& end,
                          const std::function<double(const Vec3d&)>& offAxis) {
    FastMarchingSeeds seeds;
    seeds.points = {start};
    auto time = fastMarching(speed, seeds);
    TracedPath traced{minimalPath(*time, end, {start})};
    for (const Vec3d& p : traced.path.points) traced.worstOffAxis = std::max(traced.worstOffAxis, offAxis(p));
    return traced;
}

TEST(MinimalPath, StaysOnTubeAxis) {
    // A straight tube, not aligned with the grid, with speed 1 inside and 0.001 outside.
    const double h = 0.01;
    const Vec3d a(0.06, 0.07, 0.1), b(0.40, 0.33, 0.25);
    const double tube = 0.035;
    auto speed = denseField(48, h, [&](const Vec3d& p) { return distanceToSegment(p, a, b) < tube ? 1.0 : 0.001; });
    const auto [path, worst] = traceAlongAxis(*speed, a, b, [&](const Vec3d& p) { return distanceToSegment(p, a, b); });
    ASSERT_TRUE(path.reachedSeed);
    std::printf("straight tube: %zu path points, off-axis at most %.3f voxels, length %.4f m (axis %.4f m)\n",
                path.points.size(), worst / h, path.length(), (b - a).length());
    EXPECT_LT(worst, 0.5 * h);
    EXPECT_NEAR(path.length(), (b - a).length(), h);
    EXPECT_NEAR(path.arrivalTime, (b - a).length(), 0.5 * h);
}

TEST(MinimalPath, FollowsCurvedTubeWithPeakedSpeed) {
    // A quarter torus (axis radius 0.2 m) with speed falling from 1 on the axis, like a mapped
    // JMAPT: the minimal path hugs the axis rather than cutting the corner.
    const double h = 0.01, R = 0.2, tube = 0.05;
    auto offAxis = [&](const Vec3d& p) {
        const double rho = std::hypot(p.x(), p.y());
        return std::hypot(rho - R, p.z() - 0.12);
    };
    auto speed = denseField(30, h, [&](const Vec3d& p) {
        const double u = std::max(0.0, 1.0 - offAxis(p) / tube);
        return std::max(0.001, u * u);
    });
    const Vec3d start(R, 0.0, 0.12), end(0.0, R, 0.12);
    const auto [path, worst] = traceAlongAxis(*speed, start, end, offAxis);
    ASSERT_TRUE(path.reachedSeed);
    std::printf("curved tube: off-axis at most %.3f voxels, length %.4f m (arc %.4f m)\n", worst / h, path.length(),
                0.5 * M_PI * R);
    EXPECT_LT(worst, 0.5 * h);
}

TEST(MinimalPath, ResampleKeepsEnds) {
    std::vector<Vec3d> line{Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(1, 1, 0)};
    auto out = resamplePolyline(line, 0.3);
    EXPECT_EQ(out.front(), line.front());
    EXPECT_EQ(out.back(), line.back());
    for (std::size_t i = 1; i < out.size(); ++i) EXPECT_LE((out[i] - out[i - 1]).length(), 0.3 + 1e-9);
}

} // namespace
} // namespace soma::vdb
