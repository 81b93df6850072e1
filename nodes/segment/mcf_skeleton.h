#pragma once
/// \file mcf_skeleton.h
/// \brief CGAL's mean-curvature-flow curve skeleton (Tagliasacchi et al. 2012) as a Graph:
/// polylines between junctions and leaves, per-node radius = mean distance to the surface
/// vertices that collapsed onto it. Kept in its own translation unit: CGAL is slow to compile.

#include "io/mesh.h"
#include "nodes/values/graph_value.h"

namespace soma::segment {

struct SkeletonOptions {
    double qualitySpeedTradeoff = 0.1;     ///< CGAL w_H: larger converges faster, less smooth
    bool mediallyCentered = true;          ///< pull the skeleton onto the medial axis
    double mediallyCenteredTradeoff = 0.2; ///< CGAL w_M
};

/// \brief The mean-curvature-flow skeleton of `mesh` as polylines, node scalar `radius` (m; 0 for a
/// node no surface vertex collapsed onto).
/// Throws std::invalid_argument unless `mesh` is a closed triangle mesh.
/// \param mesh    a closed, oriented 2-manifold triangle mesh, metres
/// \param options CGAL's trade-offs
/// \throw std::invalid_argument for a face CGAL cannot add (not an oriented 2-manifold) or a mesh
///        that is not closed
nodes::ShapeGraph meanCurvatureSkeleton(const io::Mesh& mesh, const SkeletonOptions& options = {});

} // namespace soma::segment
