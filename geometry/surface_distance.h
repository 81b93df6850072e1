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
    double distance = 0;              ///< m; +inf when nothing qualified
    std::uint32_t triangle = UINT32_MAX; ///< UINT32_MAX for a point cloud
    std::uint32_t vertex = UINT32_MAX;   ///< nearest vertex
};

class SurfaceDistance {
public:
    /// Keeps a reference to `surface`. A surface without triangles is treated as a point cloud.
    explicit SurfaceDistance(const io::Mesh& surface, std::size_t vertexCandidates = 10);

    /// Nearest point on the surface. `accept(triangle)` (or, for a point cloud, `accept(vertex)`)
    /// may exclude candidates, e.g. the query's own component.
    SurfacePoint nearest(const io::Vec3f& query, const std::function<bool(std::uint32_t)>& accept = {}) const;
    double distance(const io::Vec3f& query) const { return nearest(query).distance; }
    /// distance() for every point, on all threads.
    std::vector<double> distances(const std::vector<io::Vec3f>& points) const;

private:
    const io::Mesh& surface_;
    PointIndex index_;
    std::vector<std::uint32_t> firstTriangle_, vertexTriangles_; ///< CSR vertex -> triangles
    std::size_t candidates_;
};

/// Squared distance from p to triangle (a, b, c), in doubles.
double pointTriangleDistanceSquared(const io::Vec3f& p, const io::Vec3f& a, const io::Vec3f& b, const io::Vec3f& c);

} // namespace soma::geometry
