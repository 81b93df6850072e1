#pragma once
/// \file cli_help.h
/// \brief Help that is generated from the same declarations as `--help`: `soma help TOPIC`, the
/// man page (`soma help --man`) and bash completion (`soma completion bash`), whose candidates
/// come from `soma complete` so that node ids and parameters of the pipeline on the command line
/// complete after `--set`.

#include "graph/node.h"

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace soma::graph {

/// The commands `soma --help` lists (not the hidden `complete`).
std::vector<CLI::App*> visibleCommands(const CLI::App& app);

/// A command's long options as typed ("--jobs"), without --help.
std::vector<std::string> longOptions(const CLI::App& command);

/// @brief A man page (troff, section 1): the commands with their options and arguments, then every
/// node type with its ports and parameters.
/// @param app     the parsed-from declarations of `soma`
/// @param extras  documentation of the commands that parse their own arguments, by name
std::string manPage(const CLI::App& app, const NodeRegistry& nodes, const std::string& version);

/// @brief Completion candidates for the last of `words` (the words after `soma`, the last one
/// possibly empty): commands, a command's options, node types, choices of an option, and after
/// `--set` the pipeline's parameters as `name=`, `node.param=` (and an enum's values). An empty
/// list lets the shell complete file names.
std::vector<std::string> completions(CLI::App& app, const NodeRegistry& nodes, const std::vector<std::string>& words);

/// The bash script `soma completion bash` prints (source it, or put it in
/// /etc/bash_completion.d/soma).
std::string bashCompletionScript();

} // namespace soma::graph
