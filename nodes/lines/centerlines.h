#pragma once
/// \file centerlines.h
/// \brief Centerlines of the tubular parts of a shape from a vesselness map (thesis, "lines
/// extracted from the JMAPT"): regions of non-negligible vesselness and continuous tube
/// direction, then, per region, the minimal path between its two ends by fast marching with a
/// vesselness-dependent speed. Lines follow cylindrical parts, not connected components, so an
/// arm that touches the trunk keeps its own line. Graph-free; the lines.centerlines node wraps it.
///
/// Procedure:
/// 1. Candidates: active voxels with vesselness >= threshold * the largest vesselness.
/// 2. Regions: 26-connected candidates whose directions differ by at most maxAngleDeg (the sign
///    of a direction is arbitrary: |cos| counts); regions of fewer than minRegionVoxels are noise.
/// 3. Ends: the geodesic diameter of the region (unit-speed fast marching inside it: the voxel
///    farthest from any voxel, then the voxel farthest from that one); each end then moves to the
///    most tube-like voxel of the end slab (within endSlabVoxels of arrival time of the far end),
///    refined sub-voxel across the tube by a parabola through the vesselness per axis.
/// 4. Line: fast marching from one end over the whole vesselness domain with speed
///    F = floor + (1 - floor) (V / Vmax)^power, minimal path back from the other end (sub-voxel
///    descent; where it stalls, steepest descent over the voxels of T instead); the tips,
///    where the vesselness falls below tipFraction of the line's median, are trimmed (a tube's
///    tip is blob-like: the path wanders there, up to 3 voxels off the axis in the tests).

#include <openvdb/openvdb.h>
#include <openvdb/util/NullInterrupter.h>

#include <cstddef>
#include <vector>

namespace soma::lines {

struct CenterlineSettings {
    double threshold = 0.2;          ///< fraction of the largest vesselness for a region voxel
    double maxAngleDeg = 30.0;       ///< largest direction change between neighbouring region voxels
    std::size_t minRegionVoxels = 8; ///< smaller regions are dropped
    double endSlabVoxels = 3.0;      ///< thickness of the end slab searched for the most tube-like voxel
    double speedFloor = 1e-3;        ///< speed where the vesselness is 0 (a wall would break paths)
    double speedPower = 2.0;         ///< F grows as (V / Vmax)^power
    double tipFraction = 0.5;        ///< trim line ends whose vesselness is below this fraction of the line's median
    double minLength = 0.0;          ///< m: shorter lines are dropped (after trimming)
};

struct Centerline {
    std::vector<openvdb::Vec3d> points; ///< world (m), one voxel apart, from one region end to the other
    std::vector<double> vesselness;     ///< at each point (nearest voxel)
    std::size_t regionVoxels = 0;       ///< size of the region the line joins the ends of
    bool complete = true;               ///< false: even the voxel descent ended short of the start end
    /// \brief The polyline's length, metres (0 for fewer than two points).
    double length() const;
};

/// \brief Centerlines of `vesselness` (values in [0, 1], as vdb::frangiVesselness gives) with tube
/// directions `direction` (same index space), longest first. Throws std::invalid_argument for
/// mismatched transforms or an empty vesselness map.
/// \param vesselness  the tube measure per voxel
/// \param direction   the tube axis per voxel (sign arbitrary), same transform
/// \param settings    region, end, speed, trimming and length settings
/// \param interrupter polled per region (percent of the regions) and by the marches; null: never
///                    interrupted
/// \return lines of at least two points and settings.minLength, longest first
/// \throw std::invalid_argument for transforms that differ, or a vesselness with no positive value
/// \throw vdb::Interrupted when the interrupter asks
std::vector<Centerline> extractCenterlines(const openvdb::FloatGrid& vesselness, const openvdb::Vec3SGrid& direction,
                                           const CenterlineSettings& settings = {},
                                           openvdb::util::NullInterrupter* interrupter = nullptr);

} // namespace soma::lines
