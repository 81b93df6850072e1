#pragma once
/// \file mesh.h
/// \brief The triangle mesh and point cloud that every Somagraph reader produces and every
/// writer consumes: float positions in metres, z up, optional per-vertex attributes.

#include <array>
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

    std::size_t vertexCount() const { return positions.size(); }
    std::size_t triangleCount() const { return triangles.size(); }
    bool isPointCloud() const { return triangles.empty(); }
};

} // namespace soma::io
