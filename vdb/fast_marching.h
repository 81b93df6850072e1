#pragma once
/// \file fast_marching.h
/// \brief Arrival time T of a front that starts at seeds and moves with a given speed F > 0 over
/// the active voxels of a sparse grid: the eikonal equation |grad T| = 1 / F, solved by fast
/// marching (Sethian 1996), first or second order; and minimal paths by sub-voxel descent on T.
///
/// OpenVDB 10 has no eikonal solver with a speed function (tools::FastSweeping solves |grad T| = 1
/// only), so this is ours. The domain is the set of active voxels of the speed grid with a
/// positive value; everything else is a wall. Arrival times are in world time units: distance in
/// metres (the grid's voxel size) divided by the speed, so with unit speed T is the geodesic
/// distance inside the domain.
///
/// How it is computed: the domain's leaves are numbered once and each leaf learns its six face
/// neighbours, so a voxel is an index (leaf * 512 + offset) and a neighbour is an add, or one
/// table look-up at a leaf face; no accessor or hash is touched in the marching loop. Fast
/// marching itself is sequential by nature (one heap); TBB builds the tables and writes the
/// result. Second order uses the one-sided difference (3T - 4T1 + T2) / 2h where the two upwind
/// voxels are known and monotone, and falls back to first order where the quadratic has no root.
///
/// Interruption: wasInterrupted(percent) is called from the calling thread every few thousand
/// accepted voxels; an interrupted call throws vdb::Interrupted.

#include "vdb/area_projection.h" // vdb::Interrupted

#include <openvdb/openvdb.h>
#include <openvdb/util/NullInterrupter.h>

#include <limits>
#include <vector>

namespace soma::vdb {

enum class FastMarchingOrder { First = 1, Second = 2 };

/// Where the front starts: world points (arrival time 0 there, sub-voxel: the voxels within
/// FastMarchingSettings::seedRadiusVoxels of a point start at their exact distance / speed) and/or a region (every
/// active voxel of `region`, in the speed grid's index space, starts at 0).
struct FastMarchingSeeds {
    std::vector<openvdb::Vec3d> points;
    openvdb::MaskGrid::ConstPtr region;
};

struct FastMarchingSettings {
    FastMarchingOrder order = FastMarchingOrder::Second;
    /// Stop once the front passes this arrival time (voxels beyond stay unreached).
    double maxTime = std::numeric_limits<double>::infinity();
    /// Stop once the voxels nearest all these world points are accepted (empty: march on).
    std::vector<openvdb::Vec3d> stopPoints;
    /// Voxels within this distance of a seed point (voxels) start at their exact distance /
    /// speed: the point source is the singularity where fast marching loses accuracy, so an
    /// exact start over a few voxels keeps the error low everywhere (docs/cass.md has figures).
    /// Values below 1.75 count as 1.75, so that at least the 8 voxels around a point start.
    double seedRadiusVoxels = 3.0;
};

/// \brief Arrival times from `seeds` with speed `speed` (same transform, active where reached,
/// background +infinity meaning "not reached"), named "arrival_time".
/// \param speed       the domain and its speed: active voxels with a value > 0, in metres per
///                    time unit; a linear transform with cubic voxels
/// \param seeds       world points (metres) and/or an index-space region where T starts
/// \param settings    order, the time and points at which to stop, the exact seed radius
/// \param interrupter polled every few thousand accepted voxels (percent of the domain); null:
///                    never interrupted
/// \throw std::invalid_argument for a non-linear transform or non-cubic voxels, or seeds that
///        touch no domain voxel
/// \throw vdb::Interrupted when the interrupter asks
template <typename GridT>
typename GridT::Ptr fastMarching(const GridT& speed, const FastMarchingSeeds& seeds,
                                 const FastMarchingSettings& settings = {},
                                 openvdb::util::NullInterrupter* interrupter = nullptr);

struct MinimalPath {
    std::vector<openvdb::Vec3d> points; ///< world, from the target to the seed
    double arrivalTime = 0.0;           ///< T at the target
    bool reachedSeed = false;           ///< false: the descent stalled (unreached target, a flat T)
    /// \brief The polyline's length, metres.
    double length() const;
};

struct MinimalPathSettings {
    double stepVoxels = 0.25;         ///< descent step, in voxels
    double seedToleranceVoxels = 1.0; ///< stop this close to a seed point (or at T = 0 voxels)
    int maxSteps = 200000;
};

/// \brief The minimal path from `target` back to the seeds by descent on the arrival time:
/// x <- x - step * g / |g|, g the trilinear interpolation of the voxel gradients of T (central
/// differences, one-sided next to unreached voxels), so the path is sub-voxel. Ends at the
/// nearest seed point once within the tolerance, or where T is 0 (a region seed). It also stops
/// (reachedSeed false) where the gradient vanishes, after maxSteps, or when ten voxels of travel
/// do not lower T.
/// \param arrival    arrival times from fastMarching (+inf or inactive: unreached)
/// \param target     where the path starts, world (metres)
/// \param seedPoints the seed points of the march, world (metres); empty: stop only at T = 0
/// \param settings   step, seed tolerance and step limit
/// \return the path; only `target`, with reachedSeed false, when the target was not reached
template <typename GridT>
MinimalPath minimalPath(const GridT& arrival, const openvdb::Vec3d& target,
                        const std::vector<openvdb::Vec3d>& seedPoints, const MinimalPathSettings& settings = {});

/// \brief The speed of the thesis's radial symmetry graph: the JMAPT mapped linearly from its
/// range of active values onto [floor, 1], squared, so minimal paths follow symmetry axes and fall
/// back to straight lines elsewhere. Named "rsg_speed"; same topology as `jmapt`.
/// \param jmapt the joint medial-axis point transform; a constant grid maps to floor^2 everywhere
/// \param floor the speed's root at the lowest JMAPT value, in (0, 1]; 0 makes those voxels walls
openvdb::FloatGrid::Ptr symmetrySpeed(const openvdb::FloatGrid& jmapt, double floor);

/// \brief A polyline resampled at `spacing` along its length, keeping both ends (the last
/// interval may be up to 1.5 spacings: a point closer than half a spacing to the end is moved
/// onto it).
/// \param points the polyline, world (metres)
/// \param spacing arc length between points, metres; not positive: the points come back as they
///        are (also for fewer than two points)
std::vector<openvdb::Vec3d> resamplePolyline(const std::vector<openvdb::Vec3d>& points, double spacing);

extern template openvdb::FloatGrid::Ptr fastMarching<openvdb::FloatGrid>(const openvdb::FloatGrid&,
                                                                         const FastMarchingSeeds&,
                                                                         const FastMarchingSettings&,
                                                                         openvdb::util::NullInterrupter*);
extern template openvdb::DoubleGrid::Ptr fastMarching<openvdb::DoubleGrid>(const openvdb::DoubleGrid&,
                                                                           const FastMarchingSeeds&,
                                                                           const FastMarchingSettings&,
                                                                           openvdb::util::NullInterrupter*);
extern template MinimalPath minimalPath<openvdb::FloatGrid>(const openvdb::FloatGrid&, const openvdb::Vec3d&,
                                                            const std::vector<openvdb::Vec3d>&,
                                                            const MinimalPathSettings&);
extern template MinimalPath minimalPath<openvdb::DoubleGrid>(const openvdb::DoubleGrid&, const openvdb::Vec3d&,
                                                             const std::vector<openvdb::Vec3d>&,
                                                             const MinimalPathSettings&);

} // namespace soma::vdb
