#pragma once
/// \file rsg_label.h
/// \brief Semantic labelling of salient points by path voting on radial symmetry graphs (thesis,
/// "Points matching and semantic labeling through Radial Symmetry Graphs"): every path of the
/// new graph finds its nearest path in a labelled template graph under the dissimilarity of the
/// thesis's equation (4), and votes the labels of that path's ends onto its own ends. Each point
/// takes its most voted label. Labels need not be unique (`arm` on both arms): a symmetric pair
/// has near-identical paths, so only the point type can be transferred, not the side.
/// Graph-free apart from the value structs; the rsg.label node wraps it.

#include "nodes/values/graph_value.h"
#include "nodes/values/points_value.h"

#include <cstddef>
#include <string>
#include <vector>

namespace soma::rsg {

/// One path of a radial symmetry graph, reduced to what equation (4) compares.
struct SymmetryPath {
    std::size_t from = 0, to = 0; ///< indices of the end points (CASS points) in their point set
    std::vector<double> scale;    ///< SMAPT scale (m) at N points evenly spaced by arc length, from `from` to `to`
    double length = 0.0;          ///< m, along the polyline
};

/// \brief Equation (4): sum_i (s1(i) - s2(i))^2 / (s1(i) + s2(i)) + alpha (l1 - l2)^2 / (l1 + l2), in
/// metres; terms with a zero denominator count 0. `reversed` compares s1(i) with s2(N - 1 - i)
/// (the second path walked from its other end). Throws std::invalid_argument for different N.
/// \param a        the first path
/// \param b        the second path, sampled at as many points as `a`
/// \param alpha    the length term's weight
/// \param reversed walk `b` from its other end
/// \throw std::invalid_argument when the paths have different sample counts
double pathDissimilarity(const SymmetryPath& a, const SymmetryPath& b, double alpha, bool reversed = false);

/// \brief The paths of an rsg.build / rsg.clean graph: polylines whose end nodes are named
/// `cass<k>`, sampled at `samples` evenly spaced points (linear interpolation of the node
/// scalar `scale`). Throws std::invalid_argument naming the polyline when an end is not a CASS
/// node or the graph has no `scale` scalar.
/// \param graph   an rsg.build / rsg.clean graph
/// \param samples N, at least 1
/// \throw std::invalid_argument also for samples below 1 or a polyline of fewer than 2 nodes
std::vector<SymmetryPath> symmetryPaths(const nodes::ShapeGraph& graph, std::size_t samples);

struct LabelSettings {
    std::size_t samples = 10;  ///< N of equation (4)
    double lengthWeight = 1.0; ///< alpha of equation (4)
};

struct PointLabel {
    std::string label;     ///< most voted template label; "" when the point got no vote
    double confidence = 0; ///< its votes over all votes the point received, in [0, 1]
    std::size_t votes = 0; ///< all votes the point received
};

/// \brief Labels `pointCount` points joined by `paths` from the labelled `templatePaths`
/// (`templateLabels[k]` for template point k, "" = unlabelled: casts no vote). Ties go to the
/// label whose votes came from the nearer paths (smaller summed dissimilarity).
/// \param templatePaths  the template graph's paths
/// \param templateLabels a label per template point (missing or "": no vote)
/// \param paths          the new graph's paths
/// \param pointCount     the new graph's point count
/// \param settings       N and alpha of equation (4)
/// \return one label per point
/// \throw std::invalid_argument when a path ends at a point index of pointCount or more, or as
///        pathDissimilarity
std::vector<PointLabel> labelByPathVoting(const std::vector<SymmetryPath>& templatePaths,
                                          const std::vector<std::string>& templateLabels,
                                          const std::vector<SymmetryPath>& paths, std::size_t pointCount,
                                          const LabelSettings& settings = {});

} // namespace soma::rsg
