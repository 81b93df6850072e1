#pragma once
/// \file stats_command.h
/// \brief `soma stats reliability|agreement|correlate FILE...`: the stats nodes' analyses on
/// CSV files, writing CSV tables and a self-contained HTML report.

#include "graph/registry.h"

#include <string>
#include <vector>

namespace soma::nodes {

/// Exit codes: 0 success, 1 the report could not be written, 2 bad usage or bad input.
int runStatsCommand(const std::vector<std::string>& args);
void registerStatsCommand(graph::Registries& registries);

} // namespace soma::nodes
