#pragma once
/// \file geodesic_cgal.h
/// \brief Private to geodesic_length.cpp: the two CGAL geodesic solvers, behind a CGAL-free
/// interface so that CGAL's headers compile in geodesic_cgal.cpp only.

#include "nodes/measure/geodesic_length.h"

namespace soma::measure::detail {

/// A triangle mesh in double precision with its `measured` value per vertex.
struct TriangleSoup {
    std::vector<Point> positions;
    std::vector<io::Triangle> triangles;
    std::vector<double> measured;
};

/// \brief Heat-method geodesic distance (m) from each source vertex to every vertex: one CGAL
/// Surface_mesh_geodesic_distances_3 (intrinsic Delaunay) factorisation, one field per source.
/// Throws std::runtime_error when the soup is not a manifold triangle mesh.
/// \param soup    the mesh, metres
/// \param sources vertex indices
/// \return one field per source, one distance per vertex
/// \throw std::runtime_error naming the triangle that makes the mesh non-manifold
std::vector<std::vector<double>> heatDistances(const TriangleSoup& soup, const std::vector<std::uint32_t>& sources);

/// Exact shortest path between two vertices (CGAL Surface_mesh_shortest_path), from `from` to
/// `to`, with `measured` interpolated at each point. length < 0 when `to` is unreachable.
struct ExactLeg {
    double length = -1;
    std::vector<Point> points;
    std::vector<double> measured;
};
/// \brief The exact shortest path of each leg via[i] -> via[i + 1].
/// \param soup the mesh, metres
/// \param via  vertex indices, in order
/// \return via.size() - 1 legs (none for fewer than two vertices)
/// \throw std::runtime_error naming the triangle that makes the mesh non-manifold
std::vector<ExactLeg> exactShortestPaths(const TriangleSoup& soup, const std::vector<std::uint32_t>& via);

} // namespace soma::measure::detail
