#pragma once
/// \file grid_io.h
/// \brief .vdb files with provenance metadata, readable by vdb_print and Blender.

#include <openvdb/openvdb.h>

#include <filesystem>
#include <map>
#include <string>

namespace soma::vdb {

/// Calls openvdb::initialize() once, from any thread.
void initialize();

/// Writes `grids` (Blosc-compressed) with `fileMeta` as file-level string metadata.
void writeGrids(const std::filesystem::path& path, const openvdb::GridCPtrVec& grids,
                const std::map<std::string, std::string>& fileMeta = {});

/// Reads every grid; throws std::runtime_error naming the file on a missing or damaged file.
openvdb::GridPtrVec readGrids(const std::filesystem::path& path);

/// A description of each grid: name, type, class, voxel size, active voxels, value range, metadata.
std::string describeGrids(const std::filesystem::path& path);

} // namespace soma::vdb
