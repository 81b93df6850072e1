#pragma once
/// \file register.h
/// \brief Registers every value type, node type and file inspector with the engine; each node
/// family's declarations include it for their registration function and the builder's names.

#include "graph/node.h"
#include "graph/registry.h"

#include <initializer_list>
#include <string>

namespace soma::nodes {

// What every node declaration uses (graph/node.h).
using graph::asNodeError;
using graph::ComputeContext;
using graph::NodeBuilder;
using graph::NodeError;

void registerAll(graph::Registries& registries);

/// \brief Declares `subject`, the id a node that writes tables for one subject puts in their first
/// column (Table's withSubject); empty by default.
/// \param b the node's builder
inline void declareSubject(NodeBuilder& b) {
    b.text("subject", "").doc("the subject id, the first column of each table it writes");
}

/// One node type of a family: the name after the family's prefix, and its declaration.
struct NodeKind {
    const char* kind;
    graph::NodeRegistry::Declare declare;
};

/// \brief Registers a family's node types as "family.kind". The family (its folder's name) is
/// written once, so no type of the family can be filed under another prefix.
/// \param nodes  the registry
/// \param family the family's folder name ("io")
/// \param kinds  its node types
/// \throw std::logic_error as graph::NodeRegistry::add
inline void addFamily(graph::NodeRegistry& nodes, const std::string& family, std::initializer_list<NodeKind> kinds) {
    for (const NodeKind& k : kinds) nodes.add(family + "." + k.kind, k.declare);
}

// One per node family folder.
void registerValueTypes(graph::Registries& registries);
/// io.read_mesh, io.write_mesh, io.read_table.
void registerIoNodes(graph::Registries& registries);
void registerVdbNodes(graph::Registries& registries);
void registerAcquireNodes(graph::Registries& registries);
void registerAcquireScanNodes(graph::Registries& registries); ///< acquire.virtual, acquire.file, `soma scan`
void registerCleanNodes(graph::Registries& registries);
void registerRemeshNodes(graph::Registries& registries);
void registerAptNodes(graph::Registries& registries);
/// segment.skeleton, segment.body.
void registerSegmentNodes(graph::Registries& registries);
/// measure.trunk_profiles.
void registerMeasureNodes(graph::Registries& registries);
/// landmarks.markers, landmarks.label, landmarks.file.
void registerLandmarkNodes(graph::Registries& registries);
/// fit.body (the parametric body fitted to a segmented scan).
void registerFitNodes(graph::Registries& registries);
/// measure.standard (the thesis's Table 1 measurements).
void registerStandardMeasureNodes(graph::Registries& registries);
/// cass.extract.
void registerCassNodes(graph::Registries& registries);
/// fastmarch.solve, fastmarch.paths.
void registerFastMarchingNodes(graph::Registries& registries);
/// rsg.build, rsg.clean, rsg.label.
void registerRsgNodes(graph::Registries& registries);
/// lines.vesselness.
void registerLinesNodes(graph::Registries& registries);
/// stats.* nodes and the `soma stats` command.
void registerStatsNodes(graph::Registries& registries);
/// The `soma validate` command (needs nodes/stats).
void registerValidateCommand(graph::Registries& registries);
/// The `soma cohort` command (nodes/cohort).
void registerCohortCommand(graph::Registries& registries);
/// The `soma serve` command (nodes/serve).
void registerServeCommand(graph::Registries& registries);
/// The `soma retrieve` command (nodes/retrieve).
void registerRetrieveCommand(graph::Registries& registries);

} // namespace soma::nodes
