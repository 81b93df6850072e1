// The transform's values against the closed forms of the thesis: 1 at the centre of a sphere,
// c on the axis of a cylinder, invariance under scaling, sparsity, unoriented meshes.
#include "tests/vdb/apt_test_util.h"
#include "geometry/vec3.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace soma;
using soma::test::maximum;
using soma::test::samplesOf;
using soma::test::settings;
using soma::test::valueAt;
using vdb::ProjectionKernel;
using vdb::ProjectionSide;

namespace {
const openvdb::Vec3d kOrigin(0, 0, 0);
}

TEST(AptSphere, CentreIsOneAtItsOwnRadiusForEveryRadius) {
    const double voxel = 0.01;
    for (double R : {0.1, 0.2, 0.3}) {
        auto samples = samplesOf(hw::sphere(R, 4), voxel / 2);
        for (auto kernel : {ProjectionKernel::Sphere, ProjectionKernel::Gaussian}) {
            auto grid = vdb::areaProjection(samples, R, settings(voxel, kernel));
            double centre = valueAt(*grid, kOrigin);
            SCOPED_TRACE(::testing::Message() << "R " << R << " kernel " << int(kernel) << " centre " << centre);
            EXPECT_NEAR(centre, 1.0, 0.02);
            auto [peak, where] = maximum(*grid);
            EXPECT_NEAR(peak, centre, 1e-3) << "the centre is the maximum";
            // The sphere kernel is flat (all the area) wherever the ball holds the centre; the
            // Gaussian has a single peak there.
            if (kernel == ProjectionKernel::Gaussian) {
                EXPECT_LE(where.length(), voxel * 1.01);
            }
        }
    }
}

TEST(AptCylinder, AxisIsCAwayFromTheEnds) {
    const double R = 0.1, voxel = 0.01;
    auto samples = samplesOf(hw::cylinder(R, 1.0, 96), voxel / 2);
    for (double c : {0.5, 0.3}) {
        for (auto kernel : {ProjectionKernel::Sphere, ProjectionKernel::Gaussian}) {
            auto grid = vdb::areaProjection(samples, R, settings(voxel, kernel, ProjectionSide::Inward, c));
            for (double z = -0.2; z <= 0.2001; z += 0.05) {
                double v = valueAt(*grid, openvdb::Vec3d(0, 0, z));
                EXPECT_NEAR(v, c, 0.05 * c) << "c " << c << " kernel " << int(kernel) << " z " << z;
            }
        }
    }
}

TEST(AptScaling, ScalingTheMeshByKMovesTheMaximumToKRWithTheSameValue) {
    // An ellipsoid, so the answer is not a closed form; the voxel stays fixed.
    // Radii from sigma = 5 voxels up: below that the voxels, not the shape, set the values.
    const double voxel = 0.006, k = 1.5;
    const io::Mesh mesh = hw::ellipsoid(0.12, 0.09, 0.07, 4);
    std::vector<double> radii;
    for (double r = 0.06; r <= 0.1301; r += 0.01) radii.push_back(r);
    std::vector<double> scaledRadii;
    for (double r : radii) scaledRadii.push_back(k * r);
    auto a = vdb::multiscaleAreaProjection(samplesOf(mesh, voxel / 2), radii, settings(voxel), true);
    // The grid scales with the mesh (k voxel): the discrete transform is then scale-invariant too.
    auto b = vdb::multiscaleAreaProjection(samplesOf(test::scaled(mesh, k), k * voxel / 2), scaledRadii,
                                           settings(k * voxel), true);
    std::size_t bestA = 0, bestB = 0;
    std::vector<double> peakA, peakB;
    for (std::size_t i = 0; i < radii.size(); ++i) {
        peakA.push_back(maximum(*a.scales[i]).first);
        peakB.push_back(maximum(*b.scales[i]).first);
        if (peakA[i] > peakA[bestA]) bestA = i;
        if (peakB[i] > peakB[bestB]) bestB = i;
        EXPECT_NEAR(peakB[i], peakA[i], 0.02 * peakA[i]) << "radius " << radii[i];
    }
    EXPECT_EQ(bestA, bestB) << "the maximum moves from scale R to scale kR";
    EXPECT_NEAR(peakB[bestB], peakA[bestA], 0.02 * peakA[bestA]);
    EXPECT_NEAR(maximum(*b.jmapt).first, maximum(*a.jmapt).first, 0.02 * maximum(*a.jmapt).first);
    // On the same voxels as the original, the grid's alignment changes where the sup is sampled.
    auto fixed =
        vdb::multiscaleAreaProjection(samplesOf(test::scaled(mesh, k), voxel / 2), scaledRadii, settings(voxel), false);
    EXPECT_NEAR(maximum(*fixed.jmapt).first, maximum(*a.jmapt).first, 0.03 * maximum(*a.jmapt).first);
    EXPECT_NEAR(maximum(*fixed.smapt).first, k * maximum(*a.smapt).first, 0.011);
}

TEST(AptSparsity, ActiveVoxelsAreFarBelowTheDenseBox) {
    const double R = 0.2, voxel = 0.01;
    auto samples = samplesOf(hw::sphere(R, 4), voxel / 2);
    std::vector<double> radii = {0.05, 0.1, 0.15, 0.2, 0.25};
    auto stack = vdb::multiscaleAreaProjection(samples, radii, settings(voxel), true);
    for (std::size_t i = 0; i < radii.size(); ++i) {
        // The dense grid over the same extent: the mesh's box grown by R + sigma.
        double side = 2 * (R + radii[i] * 1.5) / voxel;
        double dense = side * side * side;
        double active = double(stack.scales[i]->activeVoxelCount());
        // The exact support: voxels within sigma (plus the half-diagonal of a cell) of the
        // projected sphere of radius |R - R'|.
        double shell = std::abs(R - radii[i]), reach = 0.5 * radii[i] + 0.87 * voxel;
        double support = 4.0 / 3 * M_PI * (std::pow(shell + reach, 3) - std::pow(std::max(0.0, shell - reach), 3)) /
                         std::pow(voxel, 3);
        std::printf("R' %.2f: %.0f active voxels, support bound %.0f, dense %.0f (%.1f%%)\n", radii[i], active, support,
                    dense, 100 * active / dense);
        EXPECT_GT(active, 0.5 * support);
        EXPECT_LT(active, 1.25 * support) << "radius " << radii[i];
        EXPECT_LT(active, 0.25 * dense) << "radius " << radii[i];
    }
}

TEST(AptSides, BothSidesOfARandomlyFlippedMeshStillPeakAtTheCentre) {
    const double R = 0.2, voxel = 0.01;
    auto samples = samplesOf(test::flipHalf(hw::sphere(R, 4), 11), voxel / 2);
    auto inward = vdb::areaProjection(samples, R, settings(voxel, ProjectionKernel::Sphere, ProjectionSide::Inward));
    auto both = vdb::areaProjection(samples, R, settings(voxel, ProjectionKernel::Sphere, ProjectionSide::Both));
    auto outward = vdb::areaProjection(samples, R, settings(voxel, ProjectionKernel::Sphere, ProjectionSide::Outward));
    double in = valueAt(*inward, kOrigin), out = valueAt(*outward, kOrigin), sum = valueAt(*both, kOrigin);
    EXPECT_NEAR(in + out, 1.0, 0.02) << "the flipped half projects outward";
    EXPECT_GT(in, 0.3);
    EXPECT_GT(out, 0.3);
    EXPECT_NEAR(sum, 1.0, 0.02);
    EXPECT_NEAR(maximum(*both).first, sum, 1e-3) << "the centre is the maximum";
}

TEST(AptPointCloud, ConstantDensityPointsWithNormalsGiveOneAtTheCentre) {
    const double R = 0.2, voxel = 0.01;
    io::Mesh mesh = hw::sphere(R, 5); // vertices nearly uniform on the sphere, normals radial
    std::vector<openvdb::Vec3s> normals;
    for (const io::Vec3f& n : mesh.normals) normals.push_back(geometry::toVec3s(n));
    auto points = test::pointsOf(mesh);
    double area = vdb::estimateAreaPerPoint(points);
    EXPECT_NEAR(area * points.size(), 4 * M_PI * R * R, 0.1 * 4 * M_PI * R * R);
    auto grid = vdb::areaProjection(vdb::samplePointCloud(points, normals, area), R, settings(voxel));
    EXPECT_NEAR(valueAt(*grid, kOrigin), 1.0, 0.1);
}

TEST(AptSampling, SamplesCarryTheMeshArea) {
    io::Mesh mesh = hw::torus(0.3, 0.1, 48);
    auto samples = samplesOf(mesh, 0.004);
    double area = 0;
    auto points = test::pointsOf(mesh);
    for (const auto& t : test::trianglesOf(mesh))
        area += 0.5 * (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]).length();
    EXPECT_NEAR(samples.totalArea(), area, 1e-4 * area);
    // A sliver (1 m by 1 mm) gets samples by area, not by its long edge squared.
    auto sliver = vdb::sampleTriangleMesh({{0, 0, 0}, {1, 0, 0}, {0, 0.001f, 0}}, {{0, 1, 2}}, 0.01);
    EXPECT_LE(sliver.size(), 10u);
    EXPECT_NEAR(sliver.totalArea(), 0.0005, 1e-8);
}

namespace {
struct StopAtOnce : openvdb::util::NullInterrupter {
    bool wasInterrupted(int) override { return true; }
};
} // namespace

TEST(AptInterrupt, AnInterrupterStopsTheTransform) {
    auto samples = samplesOf(hw::sphere(0.1, 2), 0.01);
    StopAtOnce stop;
    EXPECT_THROW(vdb::areaProjection(samples, 0.1, settings(0.01), &stop), vdb::Interrupted);
    EXPECT_THROW(vdb::multiscaleAreaProjection(samples, {0.05, 0.1}, settings(0.01), true, &stop), vdb::Interrupted);
}
