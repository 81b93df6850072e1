#pragma once
/// \file cass.h
/// \brief Centres of Approximate Spherical Symmetry (CASS): the salient points of a multiscale
/// area projection transform (thesis, "Centers of Approximate Spherical Symmetry"; Giachetti and
/// Lovato 2012), with their descriptors. Graph-free: the cass.extract node wraps it.
///
/// Procedure: Gaussian smoothing of every scale grid (for detection only: intensity and the scale
/// profile are read from the raw transform at the maximum's voxel); local maxima of the 4D MAPT
/// (3 x 3 x 3 voxels times 3 neighbouring scales) or of the 3D JMAPT at or above the threshold;
/// sorted by value,
/// a maximum is dropped when a stronger one of similar scale lies within the stronger one's
/// radius. Each point carries its intensity, its scale (the bias-corrected estimate
/// vdb::estimateSymmetryScale of the MAPT profile at the point: the raw argmax scale is biased
/// low by 1/(1+c) on spheres), and sphericity, elongation and flatness from the eigenvalues
/// l1 >= l2 >= l3 of the MAPT's inertia (second-moment) matrix in a ball of radius
/// k * scale: l3/l1, (l1-l2)/l1, (l2-l3)/l1 (Westin's measures, summing to 1).

#include <openvdb/openvdb.h>
#include <openvdb/util/NullInterrupter.h>

#include <vector>

namespace soma::cass {

struct CassSettings {
    double threshold = 0.2;     ///< minimum (smoothed) MAPT value of a salient point
    int smoothingVoxels = 1;    ///< Gaussian half-width in voxels; 0: no smoothing
    double similarScale = 0.5;  ///< two scales are similar when their ratio is at most 1 + this
    double neighbourhood = 1.0; ///< inertia ball radius as a fraction of the scale
    double kernelScale = 0.5;   ///< c of the transform, for the scale estimate
    bool joint = false;         ///< maxima of the 3D JMAPT instead of the 4D MAPT
};

struct CassPoint {
    openvdb::Vec3d position;        ///< metres, refined to sub-voxel by a parabola per axis
    double intensity = 0.0;         ///< the (raw) transform value at the maximum's voxel and scale
    double response = 0.0;          ///< the smoothed value there: what the threshold and ranking use
    double scale = 0.0;             ///< estimated radius of the symmetry (m)
    double peakScale = 0.0;         ///< radius R' of the maximum (the raw, biased scale; m)
    double profileSphericity = 0.0; ///< 1 sphere-like, 0 cylinder-like, from the profile across scales
    double sphericity = 0.0, elongation = 0.0, flatness = 0.0; ///< from the inertia eigenvalues
};

/// \brief CASS of a MAPT stack (`scales[i]` is the MAPT at `radii[i]`, ascending) or, with
/// settings.joint, of `jmapt` (scales may then be empty; the scale comes from `smapt`, or from the
/// profile when scales are given). Sorted by decreasing response.
/// \param radii       metres, ascending, one per scale grid (so empty when `scales` is)
/// \param scales      the MAPT per radius; may be empty only with settings.joint
/// \param jmapt       the JMAPT; needed with settings.joint, unused otherwise
/// \param smapt       the SMAPT; gives the scale with settings.joint and no scales (null: scale 0)
/// \param settings    threshold, smoothing, scale similarity, inertia ball, c, joint
/// \param interrupter called with percent from the calling thread; null: never interrupted
/// \throw std::invalid_argument when radii and scales differ in length, or for no scale grids
///        (no jmapt with settings.joint)
/// \throw vdb::Interrupted when the interrupter asks
std::vector<CassPoint> extractCass(const std::vector<double>& radii,
                                   const std::vector<openvdb::FloatGrid::ConstPtr>& scales,
                                   const openvdb::FloatGrid::ConstPtr& jmapt, const openvdb::FloatGrid::ConstPtr& smapt,
                                   const CassSettings& settings = {},
                                   openvdb::util::NullInterrupter* interrupter = nullptr);

} // namespace soma::cass
