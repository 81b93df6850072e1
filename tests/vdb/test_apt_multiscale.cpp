// The literal transform across scales (DESIGN.md): closed forms for spheres and cylinders, and
// the scale estimate that recovers the true radius from the biased argmax.
#include "tests/vdb/apt_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace soma;
using test::samplesOf;
using test::settings;
using test::valueAt;

namespace {

std::vector<double> range(double from, double to, double step) {
    std::vector<double> r;
    for (double x = from; x <= to + 1e-9; x += step) r.push_back(x);
    return r;
}

std::vector<double> profileAt(const vdb::MultiscaleAreaProjection<openvdb::FloatGrid>& stack, const openvdb::Vec3d& p) {
    std::vector<double> profile;
    for (const auto& grid : stack.scales) profile.push_back(valueAt(*grid, p));
    return profile;
}

} // namespace

TEST(AptClosedForms, ClosedFormNumbers) {
    EXPECT_DOUBLE_EQ(vdb::sphereJmaptPeak(0.5), 2.25);
    EXPECT_NEAR(vdb::sphereJmaptPeakRatio(0.5), 2.0 / 3, 1e-12);
    EXPECT_NEAR(vdb::cylinderJmaptPeak(0.5), 0.5505, 1e-4);
    EXPECT_NEAR(vdb::cylinderJmaptPeakRatio(0.5), 0.8453, 1e-4);
    EXPECT_DOUBLE_EQ(vdb::sphereCentreMapt(1, 1, 0.5), 1.0);
    EXPECT_DOUBLE_EQ(vdb::cylinderAxisMapt(1, 1, 0.5), 0.5);
}

// Sphere of radius R: the centre value is (R/R')^2 while the projected sphere (radius R - R')
// lies inside the kernel ball, 0 once it is outside; JMAPT 2.25 at R' = R / 1.5.
TEST(AptClosedForms, SphereAcrossScales) {
    const double R = 0.2, voxel = 0.01, c = 0.5;
    auto radii = range(0.11, 0.23, 0.004);
    auto stack = vdb::multiscaleAreaProjection(samplesOf(hw::sphere(R, 4), voxel / 2), radii, settings(voxel), true);
    auto profile = profileAt(stack, {0, 0, 0});
    for (std::size_t i = 0; i < radii.size(); ++i) {
        double margin = std::abs(c * radii[i] - std::abs(R - radii[i])); // shell to ball surface
        if (margin < 1.5 * voxel) continue; // the antialiased ball's edge: a ramp, not a step
        EXPECT_NEAR(profile[i], vdb::sphereCentreMapt(R, radii[i], c), 0.02 * vdb::sphereJmaptPeak(c))
            << "R' " << radii[i];
    }
    double jmapt = valueAt(*stack.jmapt, {0, 0, 0}), smapt = valueAt(*stack.smapt, {0, 0, 0});
    std::printf("sphere R %.3f: JMAPT %.4f (closed form %.4f) at R' %.4f (closed form %.4f)\n", R, jmapt,
                vdb::sphereJmaptPeak(c), smapt, R * vdb::sphereJmaptPeakRatio(c));
    // The closed form is the limit of fine voxels: on the grid the shell must be inside the ball
    // by about a voxel, i.e. R' >= (R + h) / (1 + c), where the value is (1 + c)^2 / (1 + h/R)^2.
    const double discretePeak = vdb::sphereJmaptPeak(c) / std::pow(1 + voxel / R, 2);
    EXPECT_LE(jmapt, vdb::sphereJmaptPeak(c));
    EXPECT_NEAR(jmapt, discretePeak, 0.03 * discretePeak);
    EXPECT_NEAR(smapt, (R + voxel) * vdb::sphereJmaptPeakRatio(c), voxel);
}

TEST(AptClosedForms, CylinderAcrossScales) {
    const double R = 0.1, voxel = 0.01, c = 0.5;
    auto radii = range(0.064, 0.14, 0.004);
    auto stack =
        vdb::multiscaleAreaProjection(samplesOf(hw::cylinder(R, 1.0, 96), voxel / 2), radii, settings(voxel), true);
    auto profile = profileAt(stack, {0, 0, 0});
    for (std::size_t i = 0; i < radii.size(); ++i) {
        double expected = vdb::cylinderAxisMapt(R, radii[i], c);
        double margin = c * radii[i] - std::abs(R - radii[i]);
        if (margin < 1.5 * voxel) continue; // the edge of the support: blurred by the voxels
        EXPECT_NEAR(profile[i], expected, 0.05 * expected) << "R' " << radii[i];
    }
    double jmapt = valueAt(*stack.jmapt, {0, 0, 0}), smapt = valueAt(*stack.smapt, {0, 0, 0});
    std::printf("cylinder R %.3f: JMAPT %.4f (closed form %.4f) at R' %.4f (closed form %.4f)\n", R, jmapt,
                vdb::cylinderJmaptPeak(c), smapt, R * vdb::cylinderJmaptPeakRatio(c));
    EXPECT_NEAR(jmapt, vdb::cylinderJmaptPeak(c), 0.05 * vdb::cylinderJmaptPeak(c));
    EXPECT_NEAR(smapt, R * vdb::cylinderJmaptPeakRatio(c), 0.006);
}

// The estimate on the closed-form profiles themselves, at fine and at coarse radius steps.
TEST(AptScaleEstimate, RecoversTheRadiusFromClosedFormProfiles) {
    for (double c : {0.3, 0.5}) {
        for (double relativeStep : {0.02, 0.1}) {
            for (double R : {0.1, 0.17, 0.25}) {
                const double step = relativeStep * R;
                auto radii = range(0.3 * R, 2.2 * R / (1 - c), step);
                std::vector<double> sphere, cylinder;
                for (double r : radii) {
                    sphere.push_back(vdb::sphereCentreMapt(R, r, c));
                    cylinder.push_back(vdb::cylinderAxisMapt(R, r, c));
                }
                auto s = vdb::estimateSymmetryScale(radii, sphere, c);
                auto y = vdb::estimateSymmetryScale(radii, cylinder, c);
                std::printf("c %.1f step %.2f R: sphere %+.2f%% (sphericity %.2f), cylinder %+.2f%% (%.2f)\n", c,
                            relativeStep, 100 * (s.radius / R - 1), s.sphericity, 100 * (y.radius / R - 1),
                            y.sphericity);
                double tol = relativeStep < 0.05 ? 0.02 : 0.06;
                EXPECT_NEAR(s.radius, R, tol * R) << "sphere c " << c << " step " << step << " R " << R;
                EXPECT_NEAR(y.radius, R, tol * R) << "cylinder c " << c << " step " << step << " R " << R;
                EXPECT_GT(s.sphericity, 0.5);
                EXPECT_LT(y.sphericity, 0.3);
                // Holes that remove area evenly scale the profile, not the estimate.
                for (double& v : sphere) v *= 0.6;
                EXPECT_NEAR(vdb::estimateSymmetryScale(radii, sphere, c).radius, s.radius, 1e-9);
            }
        }
    }
}

// And on real transforms of meshes, where the profile's edges are blurred by the voxels.
TEST(AptScaleEstimate, RecoversTheRadiusOfMeshedSpheresAndCylinders) {
    const double voxel = 0.01, c = 0.5;
    struct Shape {
        const char* name;
        double R;
        io::Mesh mesh;
    };
    for (Shape shape :
         {Shape{"sphere", 0.15, hw::sphere(0.15, 4)}, Shape{"sphere", 0.25, hw::sphere(0.25, 3)},
          Shape{"cylinder", 0.08, hw::cylinder(0.08, 0.8, 96)}, Shape{"cylinder", 0.12, hw::cylinder(0.12, 0.8, 96)}}) {
        auto radii = range(0.5 * shape.R, 2.1 * shape.R, 0.1 * shape.R);
        auto stack = vdb::multiscaleAreaProjection(samplesOf(shape.mesh, voxel / 2), radii, settings(voxel), true);
        auto estimate = vdb::estimateSymmetryScale(radii, profileAt(stack, {0, 0, 0}), c);
        double smapt = valueAt(*stack.smapt, {0, 0, 0});
        std::printf("%s R %.3f: SMAPT %.4f (%.1f%% low), estimate %.4f (%+.1f%%), sphericity %.2f\n", shape.name,
                    shape.R, smapt, 100 * (1 - smapt / shape.R), estimate.radius, 100 * (estimate.radius / shape.R - 1),
                    estimate.sphericity);
        EXPECT_NEAR(estimate.radius, shape.R, 0.05 * shape.R) << shape.name;
    }
}
