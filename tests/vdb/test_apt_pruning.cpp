// Sparsity of the outputs (for performance): the Gaussian kernel's pruning tolerance, and the
// sphere kernel's column sums being independent of the thread count.
#include "tests/vdb/apt_test_util.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstdio>

using namespace soma;
using vdb::ProjectionKernel;

namespace {

vdb::AreaProjectionSettings gaussian(double voxel, double tolerance) {
    vdb::AreaProjectionSettings s = test::settings(voxel, ProjectionKernel::Gaussian);
    s.gaussianTolerance = tolerance;
    return s;
}

} // namespace

// The unpruned Gaussian grid is the truth: pruning may only drop voxels below the tolerance and
// must leave every other value exactly as it was.
TEST(AptGaussianPruning, DropsExactlyTheVoxelsBelowTheToleranceAndKeepsTheOthers) {
    const double R = 0.2, voxel = 0.01, tolerance = 1e-2;
    auto samples = test::samplesOf(hw::sphere(R, 4), voxel / 2);
    auto full = vdb::areaProjection(samples, R, gaussian(voxel, 0.0));
    auto pruned = vdb::areaProjection(samples, R, gaussian(voxel, tolerance));
    auto sphere = vdb::areaProjection(samples, R, test::settings(voxel));
    std::size_t dropped = 0;
    auto acc = pruned->getConstAccessor();
    for (auto it = full->cbeginValueOn(); it; ++it) {
        if (acc.isValueOn(it.getCoord())) {
            ASSERT_EQ(acc.getValue(it.getCoord()), *it) << it.getCoord();
        } else {
            ASSERT_LE(*it, tolerance) << it.getCoord();
            ++dropped;
        }
    }
    for (auto it = pruned->cbeginValueOn(); it; ++it)
        ASSERT_TRUE(full->tree().isValueOn(it.getCoord())) << it.getCoord();
    EXPECT_EQ(pruned->activeVoxelCount() + dropped, full->activeVoxelCount());
    std::printf("Gaussian active voxels: %llu unpruned, %llu at tolerance %.0e; sphere kernel %llu\n",
                (unsigned long long)full->activeVoxelCount(), (unsigned long long)pruned->activeVoxelCount(), tolerance,
                (unsigned long long)sphere->activeVoxelCount());
    // At R' = R the sphere's area lands at its centre: a point mass whose Gaussian, peak 1, is
    // above the tolerance within d = g sqrt(2 ln(1 / tolerance)), g = sqrt(2 / pi) c R.
    const double g = std::sqrt(2 / M_PI) * 0.5 * R / voxel, d = g * std::sqrt(2 * std::log(1 / tolerance));
    const double ball = 4.0 / 3 * M_PI * d * d * d;
    EXPECT_NEAR(double(pruned->activeVoxelCount()) / ball, 1.0, 0.05);
    EXPECT_GT(double(full->activeVoxelCount()), 4.0 * double(pruned->activeVoxelCount())); // the 4 g box
    EXPECT_NEAR(test::valueAt(*pruned, openvdb::Vec3d(0.0)), 1.0, 0.02);
}

TEST(AptGaussianPruning, NegativeToleranceIsRejected) {
    auto samples = test::samplesOf(hw::sphere(0.1, 2), 0.01);
    EXPECT_THROW(vdb::areaProjection(samples, 0.1, gaussian(0.01, -1.0)), std::invalid_argument);
}

// The sphere kernel sums interior runs in fixed point, one column of leaves per task: the result
// must not depend on how the columns are spread over threads.
TEST(AptSphereKernel, OneThreadAndManyThreadsGiveBitIdenticalGrids) {
    const double R = 0.15, voxel = 0.01;
    auto samples = test::samplesOf(test::flipHalf(hw::ellipsoid(0.2, 0.15, 0.12, 3), 5), voxel / 2);
    auto settings = test::settings(voxel, ProjectionKernel::Sphere, vdb::ProjectionSide::Both);
    auto many = vdb::areaProjection(samples, R, settings);
    openvdb::FloatGrid::Ptr one;
    tbb::task_arena single(1);
    single.execute([&] { one = vdb::areaProjection(samples, R, settings); });
    ASSERT_EQ(one->activeVoxelCount(), many->activeVoxelCount());
    auto acc = many->getConstAccessor();
    for (auto it = one->cbeginValueOn(); it; ++it) {
        ASSERT_TRUE(acc.isValueOn(it.getCoord())) << it.getCoord();
        ASSERT_EQ(acc.getValue(it.getCoord()), *it) << it.getCoord();
    }
}

// Area spread over its cell and summed over a ball of rho voxels: the weights are volume
// fractions, so the output sums to the ball's volume times the mass, wherever the mass sits, and
// active voxels holding zero area (a user's grid) change nothing.
TEST(AptSphereKernel, OneVoxelsAreaSumsToTheBallVolumeAndZeroVoxelsAreIgnored) {
    const double voxel = 0.01, rho = 2.5, mass = 1e-4;
    auto splat = openvdb::DoubleGrid::create(0.0);
    splat->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
    splat->tree().setValueOn(openvdb::Coord(-3, 5, -9), mass);
    auto withZeros = splat->deepCopy();
    for (int i = 0; i < 8; ++i)
        withZeros->tree().setValueOn(openvdb::Coord(40 + i, 40, 41), 0.0); // a leaf of zeros, last
    auto grid = vdb::areaKernelSum<openvdb::DoubleGrid>(*splat, ProjectionKernel::Sphere, rho * voxel, 1.0);
    auto same = vdb::areaKernelSum<openvdb::DoubleGrid>(*withZeros, ProjectionKernel::Sphere, rho * voxel, 1.0);
    double total = 0;
    for (auto it = grid->cbeginValueOn(); it; ++it) total += *it;
    EXPECT_NEAR(total / (mass * 4.0 / 3 * M_PI * rho * rho * rho), 1.0, 5e-3);
    ASSERT_EQ(same->activeVoxelCount(), grid->activeVoxelCount());
    for (auto it = grid->cbeginValueOn(); it; ++it)
        ASSERT_EQ(same->tree().getValue(it.getCoord()), *it) << it.getCoord();
}
