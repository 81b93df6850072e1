#pragma once
/// \file mesh.h
/// \brief The triangle mesh and point cloud that every Somagraph reader produces and every
/// writer consumes: float positions in metres, z up, optional per-vertex attributes.

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace soma::io {

using Vec3f = std::array<float, 3>;
using Triangle = std::array<std::uint32_t, 3>;

/// A triangle mesh (or, with no triangles, a point cloud). Attribute arrays are either empty
/// or have one entry per vertex.
struct Mesh {
    std::vector<Vec3f> positions;                      ///< metres, z up
    std::vector<Triangle> triangles;                   ///< indices into positions
    std::vector<Vec3f> normals;                        ///< optional, unit length
    std::vector<float> gray;                           ///< optional gray level in [0, 1]
    std::vector<std::int32_t> labels;                  ///< optional per-vertex label
    std::map<std::string, std::vector<float>> scalars; ///< optional named per-vertex scalars

    /// \brief positions.size()
    std::size_t vertexCount() const { return positions.size(); }
    /// \brief triangles.size()
    std::size_t triangleCount() const { return triangles.size(); }
    /// \brief True without triangles.
    bool isPointCloud() const { return triangles.empty(); }
};

/// \brief Area of triangle `t` of `mesh`, in doubles.
/// \param mesh the mesh whose positions `t` indexes (no bounds check)
/// \param t    three vertex indices
/// \return m^2; 0 for a degenerate triangle
inline double triangleArea(const Mesh& mesh, const Triangle& t) {
    const Vec3f &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double v[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
    return 0.5 * std::sqrt(x * x + y * y + z * z);
}

/// \brief Centroid of triangle `t` of `mesh`.
/// \param mesh the mesh whose positions `t` indexes (no bounds check)
/// \param t    three vertex indices
/// \return the mean of the three corners, m
inline Vec3f triangleCentroid(const Mesh& mesh, const Triangle& t) {
    const Vec3f &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    return {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3};
}

} // namespace soma::io
