#pragma once
/// \file mesh_geometry.h
/// \brief Small geometric helpers on io::Mesh shared by cleaning and remeshing: areas, normals,
/// components, and compaction that keeps every per-vertex attribute in step with positions.

#include "io/mesh.h"

#include <cstdint>
#include <vector>

namespace soma::geometry {

using io::triangleArea; ///< m^2 (io/mesh.h)
/// \brief The unit normal of triangle `t`, by its winding (right hand: (b - a) x (c - a)).
/// \param mesh the mesh whose positions `t` indexes (no bounds check)
/// \param t    three vertex indices
/// \return the unit normal; zero when the triangle is degenerate (zero area)
io::Vec3f triangleNormal(const io::Mesh& mesh, const io::Triangle& t); ///< unit (zero when degenerate)
/// \brief Area-weighted vertex normals from the triangles' winding (the stored normals are not
/// read).
/// \param mesh a triangle mesh; triangle indices are not bounds-checked
/// \return one unit normal per vertex; zero for unreferenced vertices and where the weighted
///         sum cancels
std::vector<io::Vec3f> vertexNormals(const io::Mesh& mesh);
/// \brief Each vertex's share of the surface: a third of the area of each triangle it is in.
/// \param mesh a triangle mesh (metres)
/// \return one area per vertex, m^2; 0 for unreferenced vertices
std::vector<double> vertexAreas(const io::Mesh& mesh);
/// \brief Mean length of the triangles' edges (three per triangle: an edge that two triangles
/// share counts twice).
/// \param mesh a triangle mesh (metres)
/// \return metres; 0 without triangles
double meanEdgeLength(const io::Mesh& mesh);

/// Each vertex's neighbours across a triangle edge as compressed rows: those of v are
/// next[start[v]] .. next[start[v + 1] - 1], ascending, with the edge's length (m) beside each;
/// for graph searches over the surface (a shortest-path pass needs no half-edge mesh).
struct VertexAdjacency {
    std::vector<std::uint32_t> start, next;
    std::vector<float> length;
};
/// \brief The vertex adjacency of `mesh`'s triangle edges (see VertexAdjacency).
/// \param mesh a triangle mesh (metres); a point cloud gives empty rows
/// \return rows for every vertex, edge lengths in metres
VertexAdjacency vertexAdjacency(const io::Mesh& mesh);

/// \brief Component id per vertex (vertices joined by triangle edges; an unreferenced vertex is
/// its own component).
/// \param mesh  a triangle mesh or point cloud
/// \param count receives the number of components when not null
/// \return one id per vertex, 0 .. count - 1, numbered in the order of each component's lowest
///         vertex index
std::vector<std::uint32_t> vertexComponents(const io::Mesh& mesh, std::uint32_t* count);

/// \brief Keeps the vertices with keepVertex[v] and the triangles with keepTriangle[t] whose three
/// vertices are all kept, renumbering indices and every attribute array in the same order.
/// \param mesh             the mesh to copy from; it is not changed
/// \param keepVertex       one flag per vertex of `mesh`
/// \param keepTriangle     one flag per triangle of `mesh`
/// \param dropUnreferenced true: vertices that no kept triangle uses are dropped too (a mesh, not
///                         a point cloud)
/// \throw std::invalid_argument when a non-empty attribute array (normals, gray, labels, a scalar)
///        does not have one entry per vertex
io::Mesh compactMesh(const io::Mesh& mesh, const std::vector<bool>& keepVertex, const std::vector<bool>& keepTriangle,
                     bool dropUnreferenced);

/// \brief Appends a copy of vertex v (position and every non-empty attribute array).
/// \param mesh the mesh to grow; its triangles are not changed
/// \param v    the vertex to copy, below mesh.vertexCount() (not checked)
/// \return the new vertex's index (the old vertex count)
std::uint32_t duplicateVertex(io::Mesh& mesh, std::uint32_t v);

} // namespace soma::geometry
