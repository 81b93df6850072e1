#pragma once
/// \file mesh_geometry.h
/// \brief Small geometric helpers on io::Mesh shared by cleaning and remeshing: areas, normals,
/// components, and compaction that keeps every per-vertex attribute in step with positions.

#include "io/mesh.h"

#include <cstdint>
#include <vector>

namespace soma::geometry {

using io::triangleArea; ///< m^2 (io/mesh.h)
io::Vec3f triangleNormal(const io::Mesh& mesh, const io::Triangle& t); ///< unit (zero when degenerate)
/// Area-weighted vertex normals from the triangles' winding; zero for unreferenced vertices.
std::vector<io::Vec3f> vertexNormals(const io::Mesh& mesh);
/// Area (m^2) of each vertex's share of its triangles (a third of each); 0 for unreferenced ones.
std::vector<double> vertexAreas(const io::Mesh& mesh);
/// Mean edge length (m), 0 without triangles.
double meanEdgeLength(const io::Mesh& mesh);

/// Each vertex's neighbours across a triangle edge as compressed rows: those of v are
/// next[start[v]] .. next[start[v + 1] - 1], ascending, with the edge's length (m) beside each;
/// for graph searches over the surface (a shortest-path pass needs no half-edge mesh).
struct VertexAdjacency {
    std::vector<std::uint32_t> start, next;
    std::vector<float> length;
};
VertexAdjacency vertexAdjacency(const io::Mesh& mesh);

/// Component id per vertex (vertices joined by triangle edges; an unreferenced vertex is its own
/// component) and the number of components.
std::vector<std::uint32_t> vertexComponents(const io::Mesh& mesh, std::uint32_t* count);

/// Keeps the vertices with keep[v] (and the triangles whose three vertices are all kept),
/// renumbering indices and every attribute array. With `dropUnreferenced`, vertices that no kept
/// triangle uses are dropped too (a mesh, not a point cloud).
io::Mesh compactMesh(const io::Mesh& mesh, const std::vector<bool>& keepVertex, const std::vector<bool>& keepTriangle,
                     bool dropUnreferenced);

/// Appends a copy of vertex v's attributes (all arrays) and returns the new index.
std::uint32_t duplicateVertex(io::Mesh& mesh, std::uint32_t v);

} // namespace soma::geometry
