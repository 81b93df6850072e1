// The medial-axis relation of the thesis's Figure 12: on a cylinder with a small spherical bump
// the medial axis grows a whole new branch towards the bump, but the JMAPT is high only on the
// cylinder's axis and at the bump's centre, and low elsewhere.
#include "tests/vdb/apt_test_util.h"

#include "vdb/mesh_volume.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace soma;

namespace {

/// The shape: a capped cylinder along z (radius 0.1 m, length 0.5 m) and a sphere of radius
/// 0.05 m centred 1 cm outside its side, at z = 0, so 60% of the sphere protrudes.
struct BumpedCylinder {
    double radius = 0.10, halfLength = 0.25;
    double bumpRadius = 0.05;
    openvdb::Vec3d bumpCentre{0.11, 0.0, 0.0};

    /// Signed distance (m) of the union: the minimum of the exact distances of the two parts
    /// (exact outside, a bound inside; the zero set is the union's surface either way).
    double distance(const openvdb::Vec3d& p) const {
        const double qr = std::hypot(p.x(), p.y()) - radius, qz = std::abs(p.z()) - halfLength;
        const double cylinder = std::hypot(std::max(qr, 0.0), std::max(qz, 0.0)) + std::min(std::max(qr, qz), 0.0);
        const double sphere = (p - bumpCentre).length() - bumpRadius;
        return std::min(cylinder, sphere);
    }
    double distanceToAxis(const openvdb::Vec3d& p) const {
        const double dz = std::max(std::abs(p.z()) - halfLength, 0.0);
        return std::hypot(std::hypot(p.x(), p.y()), dz);
    }
};

/// The union's surface: its signed distance sampled in a narrow band (the interior beyond it
/// inactive and negative, as in any OpenVDB level set), then OpenVDB's volumeToMesh.
vdb::TriangleSoup meshOf(const BumpedCylinder& shape, double voxel) {
    auto sdf = openvdb::FloatGrid::create(static_cast<float>(3 * voxel));
    sdf->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
    sdf->setGridClass(openvdb::GRID_LEVEL_SET);
    auto acc = sdf->getAccessor();
    const openvdb::Vec3d lo(-0.13, -0.13, -0.28), hi(0.19, 0.13, 0.28);
    const openvdb::Coord a = sdf->transform().worldToIndexCellCentered(lo),
                         b = sdf->transform().worldToIndexCellCentered(hi);
    for (int i = a.x(); i <= b.x(); ++i)
        for (int j = a.y(); j <= b.y(); ++j)
            for (int k = a.z(); k <= b.z(); ++k) {
                const openvdb::Coord ijk(i, j, k);
                const double d = shape.distance(sdf->transform().indexToWorld(ijk));
                if (std::abs(d) < 3 * voxel)
                    acc.setValue(ijk, static_cast<float>(d));
                else if (d < 0)
                    acc.setValueOff(ijk, -sdf->background()); // inside, as a level set's interior
            }
    return vdb::signedDistanceToMesh(*sdf, 0.0, 0.0);
}

/// The largest JMAPT near the surface: in the outer half of the cylinder, outside the bump's sphere.
double nearSurfaceMaximum(const openvdb::FloatGrid& jmapt, const BumpedCylinder& shape) {
    double largest = 0;
    for (auto it = jmapt.cbeginValueOn(); it; ++it) {
        const openvdb::Vec3d p = jmapt.transform().indexToWorld(it.getCoord());
        if (shape.distanceToAxis(p) >= 0.5 * shape.radius && (p - shape.bumpCentre).length() >= shape.bumpRadius)
            largest = std::max(largest, double(*it));
    }
    return largest;
}

/// The smallest JMAPT on the segment from the axis to the bump's centre (where the medial axis
/// has its extra branch), sampled every voxel.
double minimumFromAxisToBump(const openvdb::FloatGrid& jmapt, const BumpedCylinder& shape, double voxel) {
    double smallest = 1e9;
    for (double x = 0; x <= shape.bumpCentre.x() + 1e-9; x += voxel)
        smallest = std::min(smallest, test::valueAt(jmapt, {x, 0, 0}));
    return smallest;
}

} // namespace

TEST(AptMedialAxis, JmaptOfACylinderWithABumpIsHighOnlyOnTheAxisAndAtTheBumpCentre) {
    const BumpedCylinder shape;
    const double voxel = 0.01, c = 0.5;
    const vdb::TriangleSoup mesh = meshOf(shape, voxel / 2);
    ASSERT_EQ(vdb::countBoundaryEdges(mesh.triangles), 0u) << "the union is closed";
    std::vector<double> radii;
    for (double r = 0.02; r <= 0.1201; r += 0.01) radii.push_back(r);
    auto samples = vdb::sampleTriangleMesh(mesh.points, mesh.triangles, voxel / 2);
    auto stack = vdb::multiscaleAreaProjection(samples, radii, test::settings(voxel), false);
    const openvdb::FloatGrid& jmapt = *stack.jmapt;
    const openvdb::math::Transform& xform = jmapt.transform();

    // The reference level: the closed-form JMAPT of an infinite cylinder's axis, 0.55 for c = 0.5,
    // where neither the bump (|z| < 8 cm) nor the caps (|z| > 12 cm) add to it.
    const double axisPeak = vdb::cylinderJmaptPeak(c);
    for (double z : {-0.10, 0.10})
        EXPECT_NEAR(test::valueAt(jmapt, {0, 0, z}), axisPeak, 0.05 * axisPeak) << "axis at z " << z << " m";

    // Every local maximum above half the axis level lies on the axis segment or at the bump's
    // centre (within 2 voxels), and one marks the bump's centre, higher than the axis: a sphere.
    const double threshold = 0.5 * axisPeak;
    auto maxima = test::localMaxima(jmapt, threshold);
    ASSERT_FALSE(maxima.empty());
    double nearestToBump = 1e9, farthest = 0;
    for (const test::LocalMaximum& m : maxima) {
        const openvdb::Vec3d p = xform.indexToWorld(m.ijk);
        const double off = std::min(shape.distanceToAxis(p), (p - shape.bumpCentre).length()) / voxel;
        farthest = std::max(farthest, off);
        nearestToBump = std::min(nearestToBump, (p - shape.bumpCentre).length() / voxel);
        EXPECT_LE(off, 2.0) << "maximum " << m.value << " at " << p << " is " << off
                            << " voxels from the axis and the bump centre";
    }
    EXPECT_LE(nearestToBump, 1.5) << "a maximum marks the bump's centre";
    const double bumpValue = test::valueAt(jmapt, shape.bumpCentre);
    EXPECT_GT(bumpValue, axisPeak);

    // Near the surface the JMAPT stays below half the axis level, and where the medial axis grows
    // its branch towards the bump the JMAPT dips well below it.
    const double nearSurface = nearSurfaceMaximum(jmapt, shape), dip = minimumFromAxisToBump(jmapt, shape, voxel);
    EXPECT_LT(nearSurface, 0.5 * axisPeak);
    EXPECT_LT(dip, 0.35 * axisPeak);
    std::printf(
        "bumped cylinder: %zu maxima above %.3f, farthest %.2f voxels off the axis or bump centre; bump centre %.3f "
        "(nearest maximum %.2f voxels); axis at z 0.1 m %.3f (closed form %.3f); near the surface at most %.3f "
        "(%.0f%% of it); dip between axis and bump %.3f (%.0f%%)\n",
        maxima.size(), threshold, farthest, bumpValue, nearestToBump, test::valueAt(jmapt, {0, 0, 0.1}), axisPeak,
        nearSurface, 100 * nearSurface / axisPeak, dip, 100 * dip / axisPeak);
}
