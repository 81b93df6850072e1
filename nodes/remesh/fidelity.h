#pragma once
/// \file fidelity.h
/// \brief How faithful a watertight remesh is to the open scan it closed, and the refusal of
/// surface the scan cannot account for (balloons).
///
/// A fill over a hole stays within reach of the hole's rim: even a hemisphere over a round hole
/// of radius R lies within about R of the rim. Surface farther from the scan than that is not a
/// fill but invented shape (Poisson grows closed balloons around limbs whose normals disagree,
/// and blobs in gaps): every output vertex farther from the scan than support_distance is a
/// fill vertex; fill vertices joined by edges make a fill patch, and the holes it fills are the
/// scan's boundary loops nearest to its vertices. A fill vertex farther from the scan than
/// fill_reach x the largest such loop's radius (plus the contouring's slack), or than
/// max_fill_distance at all, makes the remesh fail with where and how far.

#include "io/mesh.h"

#include <cstddef>
#include <vector>

namespace soma::remesh {

struct DistanceStats {
    double mean = 0, p95 = 0, max = 0; ///< m, every sample counted once
    /// m, each sample weighted by the surface area it stands for (Metro's measure): a tool whose
    /// tessellation is finer where it is more accurate (MeshLab's adaptive octree) does not gain
    /// by it, and a truth meshed densely on its hands does not make the hands count more.
    double areaMean = 0, areaP95 = 0;
    std::size_t count = 0;
};

/// \brief Mean, 95th percentile and maximum of distances, plainly and weighted by area.
/// `weights` (the area each distance stands for) may be empty: then every distance weighs the same.
/// \param distances metres; empty: all zero
/// \param weights   one per distance (m^2), or empty
DistanceStats summarizeDistances(std::vector<double> distances, const std::vector<double>& weights = {});

struct FidelityOptions {
    double supportDistance = 0.004; ///< m: output vertices this close to the scan are measured skin
    double fillReach = 1.5;         ///< a fill may lie this many times its hole's radius from the scan
    double maxFillDistance = 0.15;  ///< m: no fill farther from the scan than this (holes 30 cm across)
    double slack = 0.01;            ///< m added to each reach (the contouring's two voxels)
};

/// The node's `quality` table.
struct RemeshQuality {
    DistanceStats skinToSurface;    ///< every scan vertex to the output surface
    DistanceStats surfaceToSkin;    ///< measured output vertices to the scan
    double fillArea = 0;            ///< m^2: output triangles with no measured vertex
    double largestFillArea = 0;     ///< m^2: the largest connected patch of them
    double maxFillDistance = 0;     ///< m: the output vertex farthest from the scan
    double largestHoleDiameter = 0; ///< m: twice the largest boundary loop's radius (0: closed, or points)
    std::size_t holes = 0;          ///< boundary loops of the scan
    std::size_t piecesRemoved = 0;  ///< closed pieces trimmed (set by the caller)
};

/// @brief Distances both ways and the fill's extent; throws RemeshError when a fill vertex lies
/// beyond its reach (see the file comment), naming the place, the distance and the hole.
/// @param surface       the closed output (metres)
/// @param surfaceToScan distance of each output vertex to the scan (m), as finishSurface has it
/// @param scan          the cleaned scan the surface was made from (triangles or points)
/// @param options       support distance, fill reach and limit, slack (metres)
/// @throw RemeshError when a fill vertex lies beyond its reach or beyond options.maxFillDistance
RemeshQuality assessFidelity(const io::Mesh& surface, const std::vector<double>& surfaceToScan, const io::Mesh& scan,
                             const FidelityOptions& options);

} // namespace soma::remesh
