#pragma once
/// \file filter.h
/// \brief Smoothing of scalar grids: level sets stay level sets (OpenVDB's LevelSetFilter
/// renormalises and keeps the narrow band); other grids are dilated by the kernel support
/// first, because a filter only writes where voxels are already active. Mean and Gaussian on
/// other grids give tools::Filter's values to the bit, from faster passes of our own.

#include <openvdb/openvdb.h>
#include <openvdb/util/NullInterrupter.h>

namespace soma::vdb {

enum class FilterKind { Gaussian, Mean, Median };

/// Applies `iterations` passes of a (2 * widthVoxels + 1)^3 kernel to a copy of `grid`.
openvdb::FloatGrid::Ptr filterGrid(const openvdb::FloatGrid& grid, FilterKind kind, int widthVoxels, int iterations,
                                   openvdb::util::NullInterrupter* interrupter = nullptr);

} // namespace soma::vdb
