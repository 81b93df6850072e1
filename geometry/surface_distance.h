#pragma once
/// \file surface_distance.h
/// \brief Distance from points to a triangle mesh (exact point-triangle distance over the
/// triangles around the nearest vertices) or to a point cloud, for cleaning (doubled layers),
/// remeshing (which output vertices lie on measured skin) and accuracy reports.

#include "io/mesh.h"
#include "geometry/point_index.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace soma::geometry {

struct SurfacePoint {
    double distance = 0;                 ///< m; +inf when nothing qualified
    std::uint32_t triangle = UINT32_MAX; ///< UINT32_MAX for a point cloud
    std::uint32_t vertex = UINT32_MAX;   ///< nearest vertex
};

class SurfaceDistance {
public:
    /// \brief Indexes `surface`'s vertices and each vertex's triangles.
    /// \param surface          kept by reference (it must outlive this object); a surface without
    ///                         triangles is treated as a point cloud
    /// \param vertexCandidates how many nearest vertices to look around: their triangles are the
    ///                         candidates (more is safer on coarse or uneven meshes, and slower)
    explicit SurfaceDistance(const io::Mesh& surface, std::size_t vertexCandidates = 10);

    /// \brief Nearest point on the surface among the triangles of the nearest vertices.
    /// \param query  a position in metres
    /// \param accept when set, `accept(triangle)` (or, for a point cloud, `accept(vertex)`) may
    ///               exclude candidates, e.g. the query's own component; empty: accept all
    /// \return distance (m), triangle and nearest vertex; distance +inf when no candidate qualified
    SurfacePoint nearest(const io::Vec3f& query, const std::function<bool(std::uint32_t)>& accept = {}) const;
    /// \brief nearest(query).distance: metres, +inf for an empty surface.
    /// \param query a position in metres
    double distance(const io::Vec3f& query) const { return nearest(query).distance; }
    /// \brief distance() for every point, on all threads (TBB).
    /// \param points positions in metres
    /// \return one distance per point, metres
    std::vector<double> distances(const std::vector<io::Vec3f>& points) const;

private:
    const io::Mesh& surface_;
    PointIndex index_;
    std::vector<std::uint32_t> firstTriangle_, vertexTriangles_; ///< CSR vertex -> triangles
    std::size_t candidates_;
};

/// \brief Squared distance from p to triangle (a, b, c), in doubles (geometry/proximity.h's).
/// \param p the query point (metres)
/// \param a first corner
/// \param b second corner
/// \param c third corner
/// \return m^2
double pointTriangleDistanceSquared(const io::Vec3f& p, const io::Vec3f& a, const io::Vec3f& b, const io::Vec3f& c);

} // namespace soma::geometry
