#pragma once
/// \file fastmarch_params.h
/// \brief What the fastmarch.* and rsg.* nodes share: points as fast marching's seeds and targets,
/// and its `order` parameter (a path point becomes a graph node by geometry::toVec3f).

#include "graph/node.h"
#include "nodes/values/points_value.h"
#include "vdb/fast_marching.h"

#include <openvdb/openvdb.h>

#include <vector>

namespace soma::nodes {

/// \brief The world positions (m) of salient points, as fast marching takes seeds and targets.
inline std::vector<openvdb::Vec3d> positionsOf(const SalientPoints& points) {
    std::vector<openvdb::Vec3d> out;
    for (const auto& p : points.positions) out.emplace_back(p[0], p[1], p[2]);
    return out;
}

/// \brief The node's `order` choice ("first" or "second") as fast marching's order.
inline vdb::FastMarchingOrder orderParam(const graph::ComputeContext& ctx) {
    return ctx.params().text("order") == "first" ? vdb::FastMarchingOrder::First : vdb::FastMarchingOrder::Second;
}

} // namespace soma::nodes
