#pragma once
/// \file cli.h
/// \brief The `soma` command line. Exit codes: 0 success, 1 a node failed, 2 bad usage or an
/// invalid pipeline.

#include "graph/registry.h"

#include <exception>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace soma::graph {

constexpr int kExitFailed = 1; ///< a node or a command failed
constexpr int kExitUsage = 2;  ///< bad usage or an invalid pipeline

int runCli(int argc, char** argv, const Registries& registries);

/// \brief Parses the arguments of a command that parses its own (`soma stats`, `soma validate`).
/// \param app the command's declarations
/// \param args its arguments, in order
/// \return the exit code when parsing ends the command (0 after --help, kExitUsage on an error,
/// which CLI11 has printed), or nothing when the command goes on
std::optional<int> parseCommandArguments(CLI::App& app, const std::vector<std::string>& args);

/// \brief Runs a command's body; what it throws becomes "error: <what>" on stderr and an exit code.
/// \tparam UsageErrors the exception types that mean bad usage (kExitUsage); any other
/// std::exception is a failure (kExitFailed)
/// \param body the command, returning its exit code
template <typename... UsageErrors>
int exitCodeOf(const std::function<int()>& body) {
    try {
        return body();
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return (... || (dynamic_cast<const UsageErrors*>(&e) != nullptr)) ? kExitUsage : kExitFailed;
    }
}

/// The node reference (`soma nodes --markdown`, committed as docs/nodes.md).
std::string nodeReferenceMarkdown(const NodeRegistry& nodes);

} // namespace soma::graph
