#pragma once
/// \file cli.h
/// \brief The `soma` command line. Exit codes: 0 success, 1 a node failed, 2 bad usage or an
/// invalid pipeline.

#include "graph/registry.h"

namespace soma::graph {

int runCli(int argc, char** argv, const Registries& registries);

/// The node reference (`soma nodes --markdown`, committed as docs/nodes.md).
std::string nodeReferenceMarkdown(const NodeRegistry& nodes);

} // namespace soma::graph
