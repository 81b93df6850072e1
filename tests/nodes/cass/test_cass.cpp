// CASS on analytic shapes: a sphere, a capsule and a cylinder, against their known centres and radii.
#include "nodes/cass/cass.h"

#include "hw/phantoms.h"
#include "vdb/area_projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace soma::cass {
namespace {

using openvdb::Vec3d;

std::vector<CassPoint> cassOf(const io::Mesh& mesh, double voxel, std::vector<double> radii,
                              const CassSettings& s = {}) {
    openvdb::initialize();
    vdb::AreaProjectionSettings aps;
    aps.voxelSize = voxel;
    const auto samples = vdb::sampleTriangleMesh(mesh, voxel / 2);
    auto stack = vdb::multiscaleAreaProjection<openvdb::FloatGrid>(samples, radii, aps);
    std::vector<openvdb::FloatGrid::ConstPtr> scales(stack.scales.begin(), stack.scales.end());
    return extractCass(stack.radii, scales, stack.jmapt, stack.smapt, s);
}

std::vector<double> radiiFrom(double from, double to, double step) {
    std::vector<double> r;
    for (double x = from; x <= to + 1e-9; x += step) r.push_back(x);
    return r;
}

void print(const char* what, const std::vector<CassPoint>& pts, std::size_t n = 4) {
    for (std::size_t i = 0; i < std::min(n, pts.size()); ++i)
        std::printf("%s %zu/%zu: (%.4f %.4f %.4f) intensity %.3f scale %.4f (peak %.4f) sph %.3f elo %.3f flat %.3f\n",
                    what, i, pts.size(), pts[i].position[0], pts[i].position[1], pts[i].position[2], pts[i].intensity,
                    pts[i].scale, pts[i].peakScale, pts[i].sphericity, pts[i].elongation, pts[i].flatness);
}

TEST(Cass, SphereGivesOnePointAtItsCentreWithItsRadius) {
    // The radii must cover the whole profile, R / (1 + c) .. R / (1 - c), or the estimate is cut short.
    const double R = 0.12, h = 0.01;
    const auto pts = cassOf(hw::sphere(R, 4), h, radiiFrom(0.04, 0.26, 0.01));
    print("sphere", pts);
    ASSERT_EQ(pts.size(), 1u);
    EXPECT_LT(pts[0].position.length(), h);
    EXPECT_NEAR(pts[0].scale, R, 0.08 * R); // measured -6.4% at 12 voxels per radius, -2.8% at 10
    // The literal transform peaks at (1 + c)^2 = 2.25 at R / (1 + c), where the projected sphere just
    // fits in the kernel ball: at 1 cm voxels a good part of that narrow spike is lost.
    EXPECT_GT(pts[0].intensity, 1.2);
    EXPECT_GT(pts[0].sphericity, 0.7);
}

TEST(Cass, CapsuleGivesPointsAtItsCapCentres) {
    const double R = 0.1, L = 0.3, h = 0.01;
    const auto pts = cassOf(hw::capsule(R, L, 48), h, radiiFrom(0.04, 0.21, 0.01));
    print("capsule", pts, 6);
    ASSERT_GE(pts.size(), 2u);
    const Vec3d top(0, 0, L / 2), bottom(0, 0, -L / 2);
    const Vec3d a = pts[0].position, b = pts[1].position;
    const double err = std::min(std::max((a - top).length(), (b - bottom).length()),
                                std::max((a - bottom).length(), (b - top).length()));
    std::printf("capsule: the two strongest points are within %.4f m (%.2f R) of the cap centres\n", err, err / R);
    EXPECT_LT(err, 0.25 * R);
    EXPECT_NEAR(pts[0].scale, R, 0.1 * R);
    EXPECT_NEAR(pts[1].scale, R, 0.1 * R);
}

TEST(Cass, SphericitySeparatesSphereFromCylinder) {
    const double h = 0.01;
    const auto sphere = cassOf(hw::sphere(0.1, 4), h, radiiFrom(0.04, 0.21, 0.01));
    const auto cylinder = cassOf(hw::cylinder(0.08, 0.8, 48), h, radiiFrom(0.04, 0.14, 0.01));
    print("sphere", sphere, 1);
    print("cylinder", cylinder, 8);
    ASSERT_FALSE(sphere.empty());
    ASSERT_FALSE(cylinder.empty());
    // The cylinder's points lie on its axis, away from the flat ends.
    double worst = 0.0;
    for (const CassPoint& p : cylinder) worst = std::max(worst, std::hypot(p.position[0], p.position[1]));
    EXPECT_LT(worst, 1.5 * h);
    // Along the straight part (a radius or more from the flat ends, whose rims add corners).
    std::size_t along = 0;
    for (const CassPoint& p : cylinder) {
        if (std::abs(p.position[2]) > 0.4 - 0.08 - 0.03) continue;
        ++along;
        EXPECT_LT(p.sphericity, 0.5 * sphere[0].sphericity);
        EXPECT_GT(p.elongation, 0.5);
    }
    EXPECT_GE(along, 1u);
    EXPECT_GT(sphere[0].sphericity, 0.7);
}

} // namespace
} // namespace soma::cass
