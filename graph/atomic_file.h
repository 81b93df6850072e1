#pragma once
/// \file atomic_file.h
/// \brief Writing files so that readers see the old content or the new, never a mix.

#include <filesystem>
#include <string>

namespace soma::graph {

/// \brief A name in `dir` no other process or thread will pick: "<stem>.<pid>.<counter>.tmp".
/// Nothing is created.
/// \param dir  the folder
/// \param stem the name's start
std::filesystem::path uniqueTempName(const std::filesystem::path& dir, const std::string& stem);

/// \brief Writes `content` to a temporary file beside `path`, flushes it to disk (fsync), renames
/// it over `path`: readers see the old file or the new one, never a part.
/// \param path    the file; its folder is created when missing
/// \param content the bytes
/// \throw std::runtime_error naming the file when it cannot be created, written or renamed (the
///        temporary file is removed)
/// \throw std::filesystem::filesystem_error when the folder cannot be created
void writeFileAtomically(const std::filesystem::path& path, const std::string& content);

/// \brief fsync of a file or folder.
/// \param path the file or folder
/// \throw std::runtime_error naming it when it cannot be opened or synced
void syncToDisk(const std::filesystem::path& path);

} // namespace soma::graph
