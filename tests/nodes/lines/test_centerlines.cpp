// Centerlines from vesselness (lines::extractCenterlines): Gaussian tubes whose axes are known in
// closed form, straight and bent.
#include "nodes/lines/centerlines.h"
#include "vdb/vesselness.h"

#include "tests/vdb/vdb_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace soma::lines {
namespace {

using cass::test::distanceToSegment;
using openvdb::Coord;
using openvdb::Vec3d;

constexpr double kVoxel = 0.01; // m

/// A bright tube exp(-d^2 / 2 s^2) around an axis given by its distance function, on a dense box.
openvdb::FloatGrid::Ptr tubeField(const Coord& size, double s,
                                  const std::function<double(const Vec3d&)>& axisDistance) {
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.f);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(kVoxel));
    auto acc = grid->getAccessor();
    for (int i = 0; i < size[0]; ++i)
        for (int j = 0; j < size[1]; ++j)
            for (int k = 0; k < size[2]; ++k) {
                const double d = axisDistance(grid->transform().indexToWorld(Coord(i, j, k)));
                acc.setValue(Coord(i, j, k), static_cast<float>(std::exp(-d * d / (2 * s * s))));
            }
    return grid;
}

std::vector<Centerline> centerlinesOf(const openvdb::FloatGrid& field) {
    vdb::Vesselness<openvdb::FloatGrid> v = vdb::frangiVesselness(field);
    return extractCenterlines(*v.vesselness, *v.direction);
}

/// Largest distance of the line's nodes to the axis, over the nodes for which `onTubePart` holds.
double largestDistance(const Centerline& line, const std::function<double(const Vec3d&)>& axisDistance,
                       const std::function<bool(const Vec3d&)>& onTubePart) {
    double worst = 0.0;
    for (const Vec3d& p : line.points)
        if (onTubePart(p)) worst = std::max(worst, axisDistance(p));
    return worst;
}

TEST(Centerlines, StraightObliqueTubeGivesOneLineOnItsAxis) {
    const Vec3d a(0.06, 0.07, 0.06), b(0.30, 0.15, 0.13); // 26 voxels long, oblique to every axis
    const double s = 0.03;
    auto axis = [&](const Vec3d& p) { return distanceToSegment(p, a, b); };
    // The rounded tips (one s from each end) are blobs, not tubes: the path wanders there (up to
    // 2.8 voxels off, seen), so the half-voxel bound holds on the tube part.
    auto onTubePart = [&](const Vec3d& p) {
        const double t = (p - a).dot(b - a) / (b - a).lengthSqr(), margin = s / (b - a).length();
        return t > margin && t < 1 - margin;
    };
    const std::vector<Centerline> lines = centerlinesOf(*tubeField(Coord(37, 23, 20), s, axis));
    ASSERT_GE(lines.size(), 1u);
    const Centerline& line = lines.front();
    const double off = largestDistance(line, axis, onTubePart) / kVoxel;
    std::printf("straight tube: %zu lines, the first %.3f m long (axis %.3f m), at most %.3f voxel off the axis\n",
                lines.size(), line.length(), (b - a).length(), off);
    EXPECT_TRUE(line.complete);
    EXPECT_LT(off, 0.5);
    // The line spans the axis and ends in the tips, within about 2 s beyond each end.
    EXPECT_GT(line.length(), (b - a).length());
    EXPECT_LT(line.length(), (b - a).length() + 4 * s);
    for (std::size_t k = 1; k < lines.size(); ++k)
        EXPECT_LT(lines[k].length(), 0.25 * line.length()) << "a second long line";
}

TEST(Centerlines, QuarterTorusLineFollowsTheBentAxis) {
    const double major = 0.15, s = 0.03;
    const Vec3d centre(0.06, 0.06, 0.06);
    auto axis = [&](const Vec3d& p) { // distance to the arc of radius `major` in z = centre.z, angles 0 .. 90 degrees
        const Vec3d q = p - centre;
        const double angle = std::clamp(std::atan2(q.y(), q.x()), 0.0, M_PI / 2);
        return (q - Vec3d(major * std::cos(angle), major * std::sin(angle), 0.0)).length();
    };
    auto onTubePart = [&](const Vec3d& p) {
        const double angle = std::atan2(p.y() - centre.y(), p.x() - centre.x()), margin = s / major;
        return angle > margin && angle < M_PI / 2 - margin;
    };
    const std::vector<Centerline> lines = centerlinesOf(*tubeField(Coord(27, 27, 13), s, axis));
    ASSERT_GE(lines.size(), 1u);
    const Centerline& line = lines.front();
    const double off = largestDistance(line, axis, onTubePart) / kVoxel;
    const double arc = major * M_PI / 2;
    std::printf("quarter torus: %zu lines, the first %.3f m long (arc %.3f m), at most %.3f voxel off the axis\n",
                lines.size(), line.length(), arc, off);
    EXPECT_TRUE(line.complete);
    EXPECT_LT(off, 0.5);
    EXPECT_GT(line.length(), arc - 2 * s);
    EXPECT_LT(line.length(), arc + 4 * s);
}

} // namespace
} // namespace soma::lines
