#pragma once
/// \file mesh_stats.h
/// \brief Counts, bounds and topology of a mesh, for `soma inspect` and node reports.

#include "io/mesh.h"

#include <string>

namespace soma::nodes {

struct MeshStats {
    std::size_t vertices = 0, triangles = 0;
    io::Vec3f min{}, max{};           ///< bounds, metres
    double area = 0;                  ///< m^2
    double volume = 0;                ///< m^3, signed (positive when wound outward); exact for closed meshes
    std::size_t boundaryEdges = 0;    ///< edges of one triangle only
    std::size_t boundaryLoops = 0;    ///< connected chains of boundary edges (holes)
    std::size_t nonManifoldEdges = 0; ///< edges of three or more triangles
    std::size_t components = 0;       ///< connected by shared vertices
    long eulerCharacteristic = 0;     ///< V - E + F over referenced vertices
    bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0; }
};

MeshStats computeMeshStats(const io::Mesh& mesh);
std::string describeMesh(const io::Mesh& mesh);

} // namespace soma::nodes
