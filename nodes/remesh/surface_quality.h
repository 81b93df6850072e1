#pragma once
/// \file surface_quality.h
/// \brief Accuracy of a reconstructed surface against a known truth: one-sided distances both
/// ways (split by the `measured` flag), topology, triangle quality and enclosed volume. Used by
/// the tests, the benchmark and the peer comparison (tests/bench/remesh_peers.sh).

#include "io/mesh.h"
#include "nodes/remesh/fidelity.h" // DistanceStats, summarizeDistances

#include <string>
#include <vector>

namespace soma::remesh {

struct SurfaceAccuracy {
    DistanceStats resultToTruth;   ///< every result vertex (weights: a third of its triangles' area)
    DistanceStats measuredToTruth; ///< result vertices with measured = 1 (all when no flag)
    DistanceStats filledToTruth;   ///< result vertices with measured = 0
    DistanceStats truthToResult;   ///< truth vertices and triangle centroids (weights: a sixth, a half of the area)
    double volume = 0, truthVolume = 0; ///< m^3
    double volumeErrorPercent = 0;      ///< 100 (volume - truth) / truth
    std::size_t components = 0, boundaryEdges = 0, nonManifoldEdges = 0;
    long genus = -1;            ///< for one closed component, else -1
    double minAngleDeg = 0;     ///< smallest triangle angle
    double angleP5Deg = 0;      ///< 5th percentile of the triangles' smallest angle
    double meanRadiusRatio = 0; ///< 2 r_in / r_circ, 1 for equilateral
    std::size_t triangles = 0;
};

/// \brief Distances both ways, topology, triangle quality and volumes of `result` against `truth`.
/// \param result the reconstruction, metres; its `measured` scalar, when present, splits the
///               distances
/// \param truth  the known surface, metres
SurfaceAccuracy compareToTruth(const io::Mesh& result, const io::Mesh& truth);

/// \brief One line per figure, millimetres and percent, for logs and the benchmark table.
/// \param a the figures (compareToTruth)
std::string describeAccuracy(const SurfaceAccuracy& a);
/// \brief The figures as a JSON object (metres converted to mm in keys ending _mm).
/// \param a the figures (compareToTruth)
std::string accuracyJson(const SurfaceAccuracy& a);

} // namespace soma::remesh
