// The sphere kernel's two routes (areaKernelSum): the direct scatter of the stencil and the
// convolution by FFT give the same grid, voxel for voxel, on meshes, both sides and many widths.
#include "tests/vdb/apt_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace soma;
using vdb::KernelSumMethod;
using vdb::ProjectionKernel;
using vdb::ProjectionSide;

namespace {

struct Comparison {
    double largest = 0.0;         ///< of the direct grid
    double worstDifference = 0.0; ///< over the union of both grids' active voxels
    std::size_t onlyDirect = 0, onlyFourier = 0;
    double largestOnlyDirect = 0.0; ///< direct value of a voxel the Fourier route left inactive
};

Comparison compare(const openvdb::DoubleGrid& direct, const openvdb::DoubleGrid& fourier) {
    Comparison c;
    for (auto it = direct.cbeginValueOn(); it; ++it) c.largest = std::max(c.largest, *it);
    auto f = fourier.getConstAccessor();
    for (auto it = direct.cbeginValueOn(); it; ++it) {
        c.worstDifference = std::max(c.worstDifference, std::abs(*it - f.getValue(it.getCoord())));
        if (!f.isValueOn(it.getCoord())) {
            ++c.onlyDirect;
            c.largestOnlyDirect = std::max(c.largestOnlyDirect, *it);
        }
    }
    auto d = direct.getConstAccessor();
    for (auto it = fourier.cbeginValueOn(); it; ++it) {
        c.worstDifference = std::max(c.worstDifference, std::abs(*it - d.getValue(it.getCoord())));
        if (!d.isValueOn(it.getCoord())) ++c.onlyFourier;
    }
    return c;
}

openvdb::DoubleGrid::Ptr sum(const openvdb::DoubleGrid& splat, double sigma, KernelSumMethod method) {
    return vdb::areaKernelSum<openvdb::DoubleGrid>(splat, ProjectionKernel::Sphere, sigma, 1.0, nullptr, 0.0, method);
}

} // namespace

// An ellipsoid's splats at radii that put the ball from under one voxel to 12 voxels, inward and
// both sides: the routes agree to 1e-12 of the largest value, and the Fourier route leaves out
// only voxels below that level (none here, in practice: the count is reported).
TEST(AptFourierSum, EqualsTheDirectSumVoxelForVoxel) {
    const io::Mesh mesh = hw::ellipsoid(0.3, 0.2, 0.12, 4);
    const double voxel = 0.01;
    const vdb::SurfaceSamples samples = vdb::sampleTriangleMesh(mesh, voxel / 2);
    for (ProjectionSide side : {ProjectionSide::Inward, ProjectionSide::Both})
        for (double radius : {0.01, 0.05, 0.13, 0.24}) {
            auto splat = vdb::projectArea(samples, radius, voxel, side);
            const double sigma = 0.5 * radius;
            auto direct = sum(*splat, sigma, KernelSumMethod::Direct);
            auto fourier = sum(*splat, sigma, KernelSumMethod::Fourier);
            const Comparison c = compare(*direct, *fourier);
            SCOPED_TRACE("R = " + std::to_string(radius) +
                         (side == ProjectionSide::Both ? ", both sides" : ", inward"));
            ASSERT_GT(c.largest, 0.0);
            EXPECT_LE(c.worstDifference, 1e-12 * c.largest);
            EXPECT_EQ(c.onlyFourier, 0u);
            EXPECT_LE(c.largestOnlyDirect, 2e-12 * c.largest);
            EXPECT_LE(c.onlyDirect, direct->activeVoxelCount() / 10000) << "voxels left out by the Fourier route";
            std::printf("R = %.2f m, %s: %zu active, worst difference %.2e of the largest, %zu only direct\n", radius,
                        side == ProjectionSide::Both ? "both" : "inward", std::size_t(direct->activeVoxelCount()),
                        c.worstDifference / c.largest, c.onlyDirect);
        }
}

// A FloatGrid's Fourier route transforms in single precision: against the direct sum in double,
// its values agree to its rounding (measured 2e-7 of the largest on the body study) and it leaves
// out only voxels below the 1e-6 cut-off, never adding one the direct sum does not have.
TEST(AptFourierSum, FloatGridRouteInSinglePrecisionIsWithinItsCutOff) {
    const io::Mesh mesh = hw::ellipsoid(0.3, 0.2, 0.12, 4);
    const double voxel = 0.01;
    const vdb::SurfaceSamples samples = vdb::sampleTriangleMesh(mesh, voxel / 2);
    for (double radius : {0.05, 0.24}) {
        auto splat = vdb::projectArea(samples, radius, voxel, ProjectionSide::Inward);
        auto direct = sum(*splat, 0.5 * radius, KernelSumMethod::Direct);
        auto single = vdb::areaKernelSum<openvdb::FloatGrid>(*splat, ProjectionKernel::Sphere, 0.5 * radius, 1.0,
                                                             nullptr, 0.0, KernelSumMethod::Fourier);
        auto widened = openvdb::DoubleGrid::create(0.0);
        for (auto it = single->cbeginValueOn(); it; ++it) widened->tree().setValueOn(it.getCoord(), double(*it));
        const Comparison c = compare(*direct, *widened);
        SCOPED_TRACE("R = " + std::to_string(radius));
        ASSERT_GT(c.largest, 0.0);
        EXPECT_LE(c.worstDifference, 1.05e-6 * c.largest); // a voxel just under the cut-off, 1e-6 of its own largest
        EXPECT_EQ(c.onlyFourier, 0u);
        EXPECT_LE(c.largestOnlyDirect, 1.05e-6 * c.largest);
        EXPECT_LE(c.onlyDirect, direct->activeVoxelCount() / 20) << "voxels left out by the single-precision route";
        std::printf("single precision, R = %.2f m: %zu active, worst difference %.2e of the largest, %zu only direct\n",
                    radius, std::size_t(direct->activeVoxelCount()), c.worstDifference / c.largest, c.onlyDirect);
    }
}

// The automatic choice gives one of the two routes' grids: the MAPT at the sphere's centre stays 1.
TEST(AptFourierSum, AutomaticChoiceKeepsTheSphereCentreAtOne) {
    const double R = 0.2, voxel = R / 20;
    const io::Mesh mesh = hw::sphere(R, 5);
    auto s = test::settings(voxel);
    for (KernelSumMethod method : {KernelSumMethod::Automatic, KernelSumMethod::Direct, KernelSumMethod::Fourier}) {
        s.sumMethod = method;
        auto grid = vdb::areaProjection(test::samplesOf(mesh, voxel / 2), R, s);
        EXPECT_NEAR(test::valueAt(*grid, openvdb::Vec3d(0, 0, 0)), 1.0, 0.02) << int(method);
    }
}

// A splat spread over a box too large for memory: the Fourier route refuses, saying why, and the
// automatic choice falls back to the direct sum.
TEST(AptFourierSum, ABoxTooLargeIsRefusedAndAutomaticFallsBackToDirect) {
    auto splat = openvdb::DoubleGrid::create(0.0);
    splat->setTransform(openvdb::math::Transform::createLinearTransform(0.01));
    splat->tree().setValueOn(openvdb::Coord(0, 0, 0), 1e-4);
    splat->tree().setValueOn(openvdb::Coord(900, 900, 900), 1e-4);
    try {
        sum(*splat, 0.2, KernelSumMethod::Fourier);
        FAIL() << "expected an error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("more than the"), std::string::npos) << e.what();
    }
    const Comparison c =
        compare(*sum(*splat, 0.2, KernelSumMethod::Direct), *sum(*splat, 0.2, KernelSumMethod::Automatic));
    EXPECT_EQ(c.worstDifference, 0.0);
    EXPECT_EQ(c.onlyDirect + c.onlyFourier, 0u);
}

// The Gaussian kernel's two routes: the three sparse 1D passes and the FFT with the product of
// the 1D spectra. Unpruned, the passes keep every voxel of the truncated (4 g) support, down to
// values of 1e-30 of the largest; the FFT leaves out those below 1e-12 of it. Pruned (MAPT
// tolerance 1e-3), both keep the same voxels but for ties at the tolerance.
TEST(AptFourierSum, GaussianEqualsTheThreePasses) {
    const io::Mesh mesh = hw::ellipsoid(0.3, 0.2, 0.12, 4);
    const double voxel = 0.01;
    const vdb::SurfaceSamples samples = vdb::sampleTriangleMesh(mesh, voxel / 2);
    for (double radius : {0.03, 0.13, 0.24})
        for (double tolerance : {0.0, 1e-3}) {
            auto splat = vdb::projectArea(samples, radius, voxel, ProjectionSide::Inward);
            const double scale = 1.0 / (4.0 * M_PI * radius * radius);
            auto gaussian = [&](KernelSumMethod method) {
                return vdb::areaKernelSum<openvdb::DoubleGrid>(*splat, ProjectionKernel::Gaussian, 0.5 * radius, scale,
                                                               nullptr, tolerance, method);
            };
            auto passes = gaussian(KernelSumMethod::Direct), fourier = gaussian(KernelSumMethod::Fourier);
            const Comparison c = compare(*passes, *fourier);
            SCOPED_TRACE("R = " + std::to_string(radius) + ", tolerance " + std::to_string(tolerance));
            ASSERT_GT(c.largest, 0.0);
            EXPECT_LE(c.worstDifference,
                      1.001e-12 * c.largest); // a voxel just under the FFT's cut-off, 1e-12 of its own largest
            EXPECT_LE(c.largestOnlyDirect, std::max(2e-12 * c.largest, tolerance + 1e-12 * c.largest));
            if (tolerance > 0)
                EXPECT_LE(c.onlyDirect + c.onlyFourier, passes->activeVoxelCount() / 100000);
            else
                EXPECT_EQ(c.onlyFourier, 0u);
            std::printf("Gaussian R = %.2f m, tolerance %g: %zu active, worst difference %.2e of the largest, %zu only "
                        "by passes, %zu only by FFT\n",
                        radius, tolerance, std::size_t(passes->activeVoxelCount()), c.worstDifference / c.largest,
                        c.onlyDirect, c.onlyFourier);
        }
}
