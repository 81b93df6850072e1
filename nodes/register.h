#pragma once
/// \file register.h
/// \brief Registers every value type, node type and file inspector with the engine.

#include "graph/registry.h"

namespace soma::nodes {

void registerAll(graph::Registries& registries);

// One per node family folder.
void registerValueTypes(graph::Registries& registries);
void registerIoNodes(graph::Registries& registries);
void registerVdbNodes(graph::Registries& registries);
void registerAcquireNodes(graph::Registries& registries);
void registerAcquireScanNodes(graph::Registries& registries); ///< acquire.virtual, acquire.file, `soma scan`
void registerCleanNodes(graph::Registries& registries);
void registerRemeshNodes(graph::Registries& registries);
void registerAptNodes(graph::Registries& registries);
/// segment.skeleton, segment.body (issue 7).
void registerSegmentNodes(graph::Registries& registries);
/// measure.trunk_profiles (issue 7).
void registerMeasureNodes(graph::Registries& registries);
/// landmarks.markers, landmarks.label, landmarks.file (issue 8).
void registerLandmarkNodes(graph::Registries& registries);
/// measure.standard (issue 8).
void registerStandardMeasureNodes(graph::Registries& registries);
/// cass.extract (issue 6).
void registerCassNodes(graph::Registries& registries);
/// fastmarch.solve, fastmarch.paths, rsg.build, rsg.clean (issue 6).
void registerFastMarchingNodes(graph::Registries& registries);
/// lines.vesselness (issue 6).
void registerLinesNodes(graph::Registries& registries);
/// stats.* nodes, io.read_table and the `soma stats` command (when nodes/stats is built).
void registerStatsNodes(graph::Registries& registries);
/// The `soma validate` command (issue 8; needs nodes/stats).
void registerValidateCommand(graph::Registries& registries);

} // namespace soma::nodes
