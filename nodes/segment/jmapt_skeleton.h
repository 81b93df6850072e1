#pragma once
/// \file jmapt_skeleton.h
/// \brief A curve skeleton from the area projection transform (the thesis's Experiment 3): the
/// MAPT of the surface over a range of radii, Frangi vesselness over its scales, the centerlines
/// of its tubular parts (lines::extractCenterlines: an arm touching the trunk keeps its own
/// line), then those lines joined into one tree by minimal paths under the radial symmetry
/// graph's speed, (JMAPT mapped to [floor, 1])^2, so joins run along symmetry axes. The output
/// is meanCurvatureSkeleton's: polylines, node scalar `radius` (m), here the SMAPT (the scale of
/// largest MAPT, which for a tube of radius R on its axis is R: the transform's property ii).
///
/// Lines shorter than their tube's radius lie across a tube where its shape changes and are
/// dropped. Joining (Prim's order): start from the longest line; march from every node of the
/// tree; the line with the earliest arrival joins by the minimal path from that arrival point
/// back to the tree, which ends on the tree's nearest node (a junction). Lines the front cannot
/// reach (outside the JMAPT's support) or whose path descent stalls are left out and counted.
/// Branches (TEASAR's step, Sato et al. 2000): while some voxel inside the mesh lies more than
/// two tube radii from every tree node (the node's radius), the one farthest from the tree
/// (geodesic distance inside) joins it by a minimal path under the same speed; this reaches the
/// parts that are blobs rather than tubes (head, hands, feet). Touching parts closer than two
/// radii get one branch (legs touching: one foot).

#include "io/mesh.h"
#include "nodes/lines/centerlines.h"
#include "nodes/values/graph_value.h"

#include <openvdb/util/NullInterrupter.h>

#include <cstddef>

namespace soma::segment {

struct JmaptSkeletonOptions {
    /// m: the MAPT's voxel. 1 cm and radii from 2 cm (segment.jmapt_skeleton 3): at 1.5 cm and
    /// from 3 cm the thinner arms of MakeHuman's average bodies gave no centerline (docs/cass.md).
    double voxel = 0.01;
    double minRadius = 0.02;         ///< m: the MAPT's smallest radius (wrists, ankles)
    double maxRadius = 0.20;         ///< m: its largest (the trunk)
    double radiusStep = 0.01;        ///< m
    double speedFloor = 0.001;       ///< the joins' speed where the JMAPT is lowest (before squaring)
    lines::CenterlineSettings lines; ///< the centerlines of the tubular parts
    std::size_t maxBranches = 32;    ///< at most this many TEASAR branches
};

struct JmaptSkeleton {
    nodes::ShapeGraph graph;
    std::size_t lines = 0;    ///< centerlines found
    std::size_t leftOut = 0;  ///< of those, not joined to the tree
    std::size_t branches = 0; ///< TEASAR branches added
};

/// \brief The curve skeleton of a closed mesh from its MAPT (see the file's comment).
/// Throws std::invalid_argument for a mesh that is not closed or has no tubular part;
/// vdb::Interrupted when `interrupter` says so.
/// \param mesh        a closed triangle mesh, metres
/// \param options     MAPT voxel and radii (m), speed floor, centerline settings, branch limit
/// \param interrupter polled by the MAPT, vesselness, centerlines and marches; null: never
///                    interrupted
/// \return the skeleton graph (node scalar `radius`, m) and its line and branch counts
/// \throw std::invalid_argument for no triangles, a boundary edge, a voxel, radius or step not
///        positive, a largest radius below the smallest, or no centerline longer than its radius
/// \throw vdb::Interrupted when the interrupter asks
JmaptSkeleton jmaptSkeleton(const io::Mesh& mesh, const JmaptSkeletonOptions& options = {},
                            openvdb::util::NullInterrupter* interrupter = nullptr);

} // namespace soma::segment
