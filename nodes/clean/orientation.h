#pragma once
/// \file orientation.h
/// \brief Outward winding for an open scan, before anything solves on it.
///
/// Scanner software exports patches, and some are wound the other way (mirrored registration,
/// merged STL soups); Poisson then takes their normals as given and grows closed balloons. Two
/// passes:
///  1. agree: within each edge-connected piece, triangles are re-wound to agree with their
///     neighbours (breadth first across manifold edges; clean.scan has removed non-manifold edges
///     before). CGAL's orient_polygon_soup does the same but duplicates vertices where it must and
///     gives no map back to our per-vertex attributes, so this is done by hand.
///  2. outward: a scanner only sees what can be seen from outside, so the outward side of every
///     measured triangle is the one from which a ray escapes. For up to `samples` triangles of each
///     piece, rays leave the centroid along +normal and -normal (CGAL AABB tree); a ray that
///     escapes one way and is blocked the other way is a vote. Scanners look from the sides and
///     from above, never from under the floor, so a ray diving more than 30 degrees below the
///     horizontal (z up) does not count as escaping: a floor patch votes up, soles do not vote. A
///     piece whose votes say inward is flipped as a whole; a piece without votes is left.

#include "io/mesh.h"

#include <cstddef>

namespace soma::clean {

struct OrientationReport {
    std::size_t pieces = 0;           ///< edge-connected pieces of the mesh
    std::size_t rewoundTriangles = 0; ///< pass 1: re-wound to agree with their neighbours
    std::size_t flippedPieces = 0;    ///< pass 2: turned outward as a whole
    std::size_t flippedTriangles = 0; ///< in those pieces
    std::size_t undecidedPieces = 0;  ///< no ray voted
};

/// @brief Makes the winding of `mesh` (a triangle mesh, metres) agree within each piece and
/// face outward, in place; vertex normals, when present, are flipped with their pieces.
/// @param mesh    the scan, metres, z up; changed in place (only winding and normals)
/// @param samples triangles per piece whose rays vote (evenly spread over the piece)
/// @param offset  m: rays start this far off the surface, so they never hit their own triangle
/// @return the counts of pieces and of re-wound and flipped triangles; a point cloud has none
OrientationReport orientOutward(io::Mesh& mesh, std::size_t samples = 256, double offset = 1e-5);

} // namespace soma::clean
