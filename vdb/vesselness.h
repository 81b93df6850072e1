#pragma once
/// \file vesselness.h
/// \brief Hessian of a scalar grid (OpenVDB 10 has no Hessian operator: second central
/// differences math::D2<CD_SECOND> / h^2) and Frangi's vesselness (Frangi et al., MICCAI 1998)
/// of bright tubes on a dark background, with the tube direction, as sparse grids.
///
/// With eigenvalues sorted |l1| <= |l2| <= |l3| and l2, l3 < 0 (a bright ridge across two
/// directions): V = (1 - exp(-Ra^2 / 2a^2)) exp(-Rb^2 / 2b^2) (1 - exp(-S^2 / 2c^2)),
/// Ra = |l2| / |l3| (line vs plate), Rb = |l1| / sqrt(|l2 l3|) (line vs blob),
/// S = |H|_F (structure vs flat noise); V = 0 elsewhere. The direction is l1's eigenvector (along
/// the tube). c defaults to half the largest S over the grid, as Frangi suggests. The output
/// covers the input's active voxels, 0 where the 3^3 stencil leaves the active set (the edge of
/// a sparse grid is not a ridge); TBB over leaves, one output leaf per task.

#include "vdb/area_projection.h" // vdb::Interrupted

#include <openvdb/openvdb.h>
#include <openvdb/util/NullInterrupter.h>

#include <vector>

namespace soma::vdb {

struct VesselnessSettings {
    double alpha = 0.5;     ///< sensitivity to Ra (plate vs line)
    double beta = 0.5;      ///< sensitivity to Rb (blob vs line)
    double structure = 0.0; ///< c, in the grid's value units per m^2; 0: half the largest |H|
};

/// \brief The Hessian (world units: value / m^2) at a voxel, row-major 3 x 3, by second central
/// differences (inactive neighbours read as their stored, usually background, values).
/// \param grid a scalar grid with cubic voxels (only voxelSize()[0] is used)
/// \param ijk  the voxel, index space
template <typename GridT>
openvdb::math::Mat3d hessianAt(const GridT& grid, const openvdb::Coord& ijk);

template <typename GridT>
struct Vesselness {
    typename GridT::Ptr vesselness;    ///< in [0, 1], named "vesselness"
    openvdb::Vec3SGrid::Ptr direction; ///< unit tube direction where vesselness > 0, named "direction"
};

/// \brief Frangi's vesselness of bright tubes over the active voxels of `grid`, with the tube
/// direction (see the file comment).
/// \param grid        a scalar grid with cubic voxels (only voxelSize()[0] is used)
/// \param settings    alpha, beta and c; c = 0 (the default) takes half the largest |H|_F over the
///                    voxels whose whole 3^3 stencil is active
/// \param interrupter polled once, between the pass that finds c and the pass that writes V
/// \return vesselness with the input's topology (0 where the stencil leaves the active set or the
///         tube test fails), direction active only where V > 0
/// \throw vdb::Interrupted when the interrupter asks
template <typename GridT>
Vesselness<GridT> frangiVesselness(const GridT& grid, const VesselnessSettings& settings = {},
                                   openvdb::util::NullInterrupter* interrupter = nullptr);

/// \brief Vesselness of several grids (the MAPT's scales), per voxel the most tube-like: the
/// largest vesselness, with the direction at that grid. Each grid gets its own c when
/// settings.structure is 0.
/// \param grids       the scales, each a scalar grid with cubic voxels, same transform
/// \param settings    as for frangiVesselness, applied to every grid
/// \param interrupter polled before each grid (percent: grids done)
/// \return the first grid's topology, widened by the voxels later grids add
/// \throw std::invalid_argument for no grid
/// \throw vdb::Interrupted when the interrupter asks
Vesselness<openvdb::FloatGrid> multiscaleVesselness(const std::vector<openvdb::FloatGrid::ConstPtr>& grids,
                                                    const VesselnessSettings& settings = {},
                                                    openvdb::util::NullInterrupter* interrupter = nullptr);

extern template openvdb::math::Mat3d hessianAt<openvdb::FloatGrid>(const openvdb::FloatGrid&, const openvdb::Coord&);
extern template Vesselness<openvdb::FloatGrid> frangiVesselness<openvdb::FloatGrid>(const openvdb::FloatGrid&,
                                                                                    const VesselnessSettings&,
                                                                                    openvdb::util::NullInterrupter*);

} // namespace soma::vdb
