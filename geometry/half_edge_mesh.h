#pragma once
/// \file half_edge_mesh.h
/// \brief A scan's topology on OpenMesh's half-edge mesh: boundary loops in order with their
/// perimeters and spans (the hole sizes), non-manifold vertices, one-ring queries; and
/// decimation by OpenMesh's quadric Decimater.
///
/// What OpenMesh does here and what stays in arrays (geometry/mesh_topology.h,
/// geometry/mesh_geometry.h), with the figures that chose each: docs/geometry_libraries.md. In
/// short: a half-edge mesh holds at most two triangles on an edge, so counts that must describe
/// any file (edges used three times, loops of a non-manifold scan) are taken from the triangle
/// list; ordered walks (a hole's outline, a vertex's ring) and collapses need the half-edges.
///
/// OpenMesh stays in half_edge_mesh.cpp: this header names none of its types.

#include "io/mesh.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace soma::geometry {

/// One boundary loop (a hole's outline, or the open rim of a patch).
struct BoundaryLoop {
    std::vector<std::uint32_t> vertices; ///< in walking order, indices into the io::Mesh
    double perimeter = 0;                ///< m: sum of the loop's edge lengths
    /// m: the largest distance between two of its vertices (a hole's width across). Exact up to
    /// 2048 vertices; longer loops use 2048 vertices evenly spaced along them, so the span may
    /// fall short by at most perimeter / 2048.
    double span = 0;
};

/// @brief The half-edge form of a triangle mesh, built once and queried.
///
/// Built from an io::Mesh with the same vertex numbering. A triangle the half-edge structure
/// cannot hold (a third triangle on an edge, or one whose corner fans cannot be linked, as at
/// a vertex where two surfaces touch) is left out and listed in refusedTriangles(); triangles
/// with a repeated corner are left out too (listed in degenerateTriangles()).
class HalfEdgeMesh {
public:
    /// \brief Builds the half-edge form of `mesh` (positions only; attributes stay in the io::Mesh).
    /// \param mesh triangles indexing its positions (metres); a point cloud gives isolated vertices
    /// \throw std::invalid_argument naming the triangle when one uses a vertex the mesh lacks
    explicit HalfEdgeMesh(const io::Mesh& mesh);
    ~HalfEdgeMesh();
    HalfEdgeMesh(HalfEdgeMesh&&) noexcept;
    HalfEdgeMesh& operator=(HalfEdgeMesh&&) noexcept;

    /// \brief Vertices held: all of the input's, referenced or not.
    std::size_t vertexCount() const;
    std::size_t triangleCount() const; ///< triangles held (input minus refused and degenerate)

    /// \brief Every boundary loop, longest perimeter first. Where triangles were refused, a loop
    /// with an edge that two input triangles share (it runs around a refused triangle) is no hole
    /// of the input and is left out.
    /// \return the loops with perimeters and spans in metres; empty for a closed mesh
    std::vector<BoundaryLoop> boundaryLoops() const;
    /// \brief The neighbours of v across an edge, in the fan's order (counter-clockwise seen from
    /// outside for consistently wound triangles).
    /// \param v a vertex index of the input io::Mesh
    /// \return neighbour indices; empty for an isolated vertex
    /// \throw std::out_of_range when v is not below vertexCount()
    std::vector<std::uint32_t> oneRing(std::uint32_t v) const;
    /// \brief Vertices whose triangles form more than one fan (two surfaces touching at a point),
    /// ascending.
    std::vector<std::uint32_t> nonManifoldVertices() const;
    /// \brief Input triangle indices the half-edge structure refused (see the class comment),
    /// ascending.
    const std::vector<std::uint32_t>& refusedTriangles() const;
    /// \brief Input triangle indices with a repeated corner, left out, ascending.
    const std::vector<std::uint32_t>& degenerateTriangles() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

struct DecimateOptions {
    std::size_t targetVertices = 50000; ///< stop at this many vertices (or when no collapse is allowed)
    /// degrees: no collapse turns a triangle's normal by more than this (OpenMesh
    /// ModNormalFlippingT); 0 turns the bound off.
    double maxNormalDeviation = 30;
    /// No collapse leaves a triangle with an aspect ratio (longest edge over its height) above
    /// this (ModAspectRatioT's bound); 0 turns the bound off.
    double maxAspectRatio = 0;
    /// Boundary vertices stay where they are and are never collapsed, so holes keep their
    /// outlines and sizes (a scan's holes are data, not noise).
    bool keepBoundary = true;
    /// m: no collapse adds more than this quadric error (the squared distance to the planes of
    /// the vertex's original triangles, square-rooted); 0 turns the bound off.
    double maxError = 0;
    /// true: each collapse is the cheapest of `samples` random candidates (OpenMesh
    /// McDecimaterT); false: the cheapest of all, from a priority queue (DecimaterT), slower.
    /// Figures for both: docs/geometry_libraries.md.
    bool multipleChoice = true;
    unsigned samples = 8;
};

/// \brief `mesh` with fewer vertices by quadric-error halfedge collapses (OpenMesh Decimater,
/// ModQuadricT, under the bounds of `options`).
///
/// Kept vertices keep their positions and every per-vertex attribute (normals, gray, labels,
/// scalars), so the output is a subset of the input's vertices. Refused and degenerate
/// triangles (HalfEdgeMesh) are dropped. Unreferenced vertices are dropped.
/// \param mesh    the triangle mesh to decimate (metres); it is not changed
/// \param options the target vertex count and the bounds on each collapse
/// \return the decimated mesh: options.targetVertices vertices, or more where the bounds or
///         locked boundary vertices stop the collapses first
/// \throw std::invalid_argument when targetVertices is 0, or as HalfEdgeMesh does
/// \throw std::logic_error when OpenMesh's Decimater does not initialize
io::Mesh decimate(const io::Mesh& mesh, const DecimateOptions& options);

} // namespace soma::geometry
