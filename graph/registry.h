#pragma once
/// \file registry.h
/// \brief Everything the CLI knows about: node types, value types, and file inspectors.

#include "graph/build_info.h"
#include "graph/node.h"
#include "graph/value.h"

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace soma::graph {

/// How `soma inspect` reads a mesh: "mm", "cm", "dm", "m" and "x", "y", "z", "-x", "-y", "-z",
/// or empty for the automatic guess (io/body_frame.h).
struct InspectOptions {
    std::string units, up;
};

/// Describes a file for `soma inspect`; throws std::runtime_error naming the file on bad input.
using Inspector = std::function<std::string(const std::filesystem::path&, const InspectOptions&)>;

/// A subcommand contributed by a node family (e.g. `soma stats`): gets the arguments after
/// its name and returns the exit code (0 ok, 1 failure, 2 bad usage).
struct Command {
    std::string doc;
    std::function<int(const std::vector<std::string>& args)> run;
};

struct Registries {
    NodeRegistry nodes;
    ValueTypeRegistry values;
    std::map<std::string, Inspector> inspectors; ///< by lowercase extension, e.g. ".vdb"
    std::map<std::string, Command> commands;     ///< extra `soma NAME ...` subcommands
    BuildInfo build = engineBuildInfo();         ///< `soma --version`; node families add their libraries
};

} // namespace soma::graph
