#pragma once
/// \file atomic_file.h
/// \brief Writing files so that readers see the old content or the new, never a mix.

#include <filesystem>
#include <string>

namespace soma::graph {

/// A name in `dir` no other process or thread will pick: "<stem>.<pid>.<counter>.tmp".
std::filesystem::path uniqueTempName(const std::filesystem::path& dir, const std::string& stem);

/// Writes `content` to a temporary file beside `path`, flushes it to disk, renames it over `path`.
void writeFileAtomically(const std::filesystem::path& path, const std::string& content);

/// fsync of a file or folder; throws std::runtime_error naming it on failure.
void syncToDisk(const std::filesystem::path& path);

} // namespace soma::graph
