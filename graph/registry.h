#pragma once
/// \file registry.h
/// \brief Everything the CLI knows about: node types, value types, and file inspectors.

#include "graph/node.h"
#include "graph/value.h"

#include <filesystem>
#include <functional>
#include <map>
#include <string>

namespace soma::graph {

/// Describes a file for `soma inspect`; throws std::runtime_error naming the file on bad input.
using Inspector = std::function<std::string(const std::filesystem::path&)>;

struct Registries {
    NodeRegistry nodes;
    ValueTypeRegistry values;
    std::map<std::string, Inspector> inspectors; ///< by lowercase extension, e.g. ".vdb"
};

} // namespace soma::graph
