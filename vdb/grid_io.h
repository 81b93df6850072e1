#pragma once
/// \file grid_io.h
/// \brief .vdb files with provenance metadata, readable by vdb_print and Blender.

#include <openvdb/openvdb.h>

#include <filesystem>
#include <map>
#include <string>

namespace soma::vdb {

/// \brief Calls openvdb::initialize() once, from any thread (std::call_once); the other
/// functions here call it themselves.
void initialize();

/// \brief Writes `grids` (Blosc-compressed) with `fileMeta` as file-level string metadata.
/// \param path     the .vdb file, replaced in place (not atomically)
/// \param grids    the grids, written with their names and metadata
/// \param fileMeta key -> value, stored as openvdb::StringMetadata on the file; empty: none
/// \throw openvdb::IoError (from openvdb::io::File) when the file cannot be written; not
///        wrapped, unlike readGrids
void writeGrids(const std::filesystem::path& path, const openvdb::GridCPtrVec& grids,
                const std::map<std::string, std::string>& fileMeta = {});

/// \brief Reads every grid, fully loaded (no delayed loading: the file may be replaced after
/// the call returns).
/// \param path the .vdb file
/// \return the grids in file order
/// \throw std::runtime_error naming the file on a missing or damaged file (any openvdb::Exception)
openvdb::GridPtrVec readGrids(const std::filesystem::path& path);

/// \brief A description of each grid: name, type, class, voxel size (m), active voxels, world
/// bounds (m), value range and background (float grids), metadata (bar OpenVDB's file_* entries).
/// \param path the .vdb file
/// \return multi-line text, one block per grid
/// \throw std::runtime_error as readGrids does
std::string describeGrids(const std::filesystem::path& path);

} // namespace soma::vdb
