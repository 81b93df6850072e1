#pragma once
// Shared helpers for the cass suite: dense analytic fields and distances to a tube's axis.
#include <openvdb/openvdb.h>

#include <algorithm>
#include <functional>

namespace soma::cass::test {

/// A dense box of `n`^3 active voxels (voxel h, origin at the corner) holding f(world).
inline openvdb::FloatGrid::Ptr denseField(int n, double h, const std::function<double(const openvdb::Vec3d&)>& f) {
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(h));
    auto acc = grid->getAccessor();
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                const openvdb::Coord c(i, j, k);
                acc.setValue(c, static_cast<float>(f(grid->transform().indexToWorld(c))));
            }
    return grid;
}

/// Distance from `p` to the segment from `a` to `b`.
inline double distanceToSegment(const openvdb::Vec3d& p, const openvdb::Vec3d& a, const openvdb::Vec3d& b) {
    const openvdb::Vec3d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.lengthSqr(), 0.0, 1.0);
    return (p - (a + t * ab)).length();
}

} // namespace soma::cass::test
