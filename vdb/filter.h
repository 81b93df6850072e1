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

/// \brief Applies `iterations` passes of a (2 * widthVoxels + 1)^3 kernel to a copy of `grid`.
///
/// A level set (GRID_LEVEL_SET) goes through tools::LevelSetFilter; any other grid's active set
/// is first dilated by widthVoxels * iterations voxels (faces, edges and corners), then filtered:
/// Mean and Gaussian by our separable box passes (Gaussian as four box passes), Median by
/// tools::Filter.
/// \param grid        the grid to smooth; it is not changed
/// \param kind        Gaussian, Mean or Median
/// \param widthVoxels the kernel's half width, voxels (at least 1)
/// \param iterations  passes of the kernel (at least 1)
/// \param interrupter polled between passes (and inside OpenVDB's filters); an interrupted call
///        does not throw: it returns the copy with the passes done so far
/// \return a new grid, same transform and name
/// \throw std::invalid_argument when widthVoxels or iterations is below 1
openvdb::FloatGrid::Ptr filterGrid(const openvdb::FloatGrid& grid, FilterKind kind, int widthVoxels, int iterations,
                                   openvdb::util::NullInterrupter* interrupter = nullptr);

} // namespace soma::vdb
