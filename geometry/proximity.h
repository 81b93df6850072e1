#pragma once
/// \file proximity.h
/// \brief Closest point on a triangle, robust to the zero-area triangles that scans contain.

#include <openvdb/math/Proximity.h>

#include <limits>

namespace soma::geometry {

/// \brief The point of triangle (a, b, c) closest to p. OpenVDB's Voronoi-region test (Ericson,
/// Real-Time Collision Detection 5.1.5) divides by the triangle's area in the face region, so a
/// zero-area triangle falls back to the nearest point of its three edges.
/// \param p the query point
/// \param a first corner, in the same unit and frame as p
/// \param b second corner
/// \param c third corner
/// \return the closest point; a when all three corners coincide
inline openvdb::Vec3d closestPointOnTriangle(const openvdb::Vec3d& p, const openvdb::Vec3d& a, const openvdb::Vec3d& b,
                                             const openvdb::Vec3d& c) {
    if ((b - a).cross(c - a).lengthSqr() > 0) {
        openvdb::Vec3d barycentric;
        return openvdb::math::closestPointOnTriangleToPoint(a, b, c, p, barycentric);
    }
    openvdb::Vec3d best = a;
    double bestSquared = std::numeric_limits<double>::infinity();
    const openvdb::Vec3d corners[3] = {a, b, c};
    for (int i = 0; i < 3; ++i) {
        const openvdb::Vec3d &u = corners[i], &v = corners[(i + 1) % 3];
        double t = 0;
        openvdb::Vec3d q = (v - u).lengthSqr() > 0 ? openvdb::math::closestPointOnSegmentToPoint(u, v, p, t) : u;
        if ((q - p).lengthSqr() < bestSquared) bestSquared = (q - p).lengthSqr(), best = q;
    }
    return best;
}

/// \brief Squared distance from p to triangle (a, b, c), zero-area triangles included.
/// \param p the query point
/// \param a first corner, in the same unit as p
/// \param b second corner
/// \param c third corner
/// \return the squared distance, in the square of the points' unit (m^2 for metres)
inline double pointTriangleDistanceSquared(const openvdb::Vec3d& p, const openvdb::Vec3d& a, const openvdb::Vec3d& b,
                                           const openvdb::Vec3d& c) {
    return (closestPointOnTriangle(p, a, b, c) - p).lengthSqr();
}

} // namespace soma::geometry
