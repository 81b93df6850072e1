#pragma once
/// \file level_set_remesh.h
/// \brief The sparse-volume side of remeshing (OpenVDB): contouring an implicit function on a
/// two-level sparse band, and hole closing of a scan by morphological closing of its distance field.

#include "io/mesh.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace soma::remesh {

/// Reports the fraction done and the step under way; may throw to cancel.
using Progress = std::function<void(double, const std::string&)>;

/// Evaluates an implicit function (negative inside) at many points.
using ImplicitFunction = std::function<void(const std::vector<io::Vec3f>&, std::vector<float>&)>;

struct ContourOptions {
    double voxel = 0.004;                ///< m, final sampling step
    int coarseFactor = 4;                ///< the band is found on a grid this many times coarser
    double adaptivity = 0.0;             ///< volumeToMesh adaptivity in [0, 1]
    std::size_t maxSamples = 40'000'000; ///< bound on evaluations (memory and time)
    /// moveOntoZero's Newton steps after contouring (0: volumeToMesh's positions, which
    /// interpolate f linearly between samples and so miss the zero of a steep, curved f).
    int zeroSteps = 2;
};

/// \brief Zero level of `f` inside the box [lo, hi]: f is sampled on a coarse lattice, the cells where
/// it changes sign (and their neighbours) are resampled at `voxel`, and OpenVDB's volumeToMesh
/// contours the sparse grid. Triangles wound outward. Throws RemeshError past maxSamples.
/// \param f       the implicit function, negative inside
/// \param lo      the box's lowest corner, metres
/// \param hi      the box's highest corner, metres
/// \param options voxel (m), coarse factor, adaptivity, sample bound
/// \throw RemeshError when the coarse lattice or the band would need more than maxSamples
///        samples, or when f has no zero crossing in the box
io::Mesh contourImplicit(const ImplicitFunction& f, const io::Vec3f& lo, const io::Vec3f& hi,
                         const ContourOptions& options);

/// \brief Moves a contoured mesh's vertices onto f = 0: `steps` Newton steps along f's gradient
/// (central differences at voxel / 8), at most half a voxel in all. Where the moves make the
/// surface cross itself, those triangles and two rings around them go back (up to 3 rounds, then all).
/// True when the result was checked free of self-intersections (CGAL PMP); false when nothing
/// moved (steps <= 0, or every vertex went back).
/// \param f     the implicit function the mesh was contoured from
/// \param mesh  the contoured mesh, metres; its positions change in place
/// \param voxel the contouring voxel, metres
/// \param steps Newton steps; 0 or fewer: nothing moves
/// \throw RemeshError when the mesh is not an oriented 2-manifold (SelfIntersectionTest)
bool moveOntoZero(const ImplicitFunction& f, io::Mesh& mesh, double voxel, int steps);

/// \brief Per component of `mesh` (`component`: geometry::vertexComponents, `count` of them), whether
/// its bounding box reaches `size` m along at least `axes` axes. Pieces under two voxels across
/// are volumeToMesh's sub-voxel blobs: no contouring at that voxel resolves a shape that small.
/// \param mesh      the mesh, metres
/// \param component per vertex, its component index (< count)
/// \param count     the number of components
/// \param size      metres
/// \param axes      how many of x, y, z the box must reach `size` along (1-3; 0: all pass)
/// \return one flag per component
std::vector<bool> piecesAtLeast(const io::Mesh& mesh, const std::vector<std::uint32_t>& component, std::uint32_t count,
                                double size, int axes = 1);

struct ClosingOptions {
    double voxel = 0.004; ///< m
    /// m: holes up to this width close. 9 cm closes the virtual scanner's armpits on 13 of 15
    /// scans (7 cm on the other two; docs/geometry_libraries.md).
    double holeSize = 0.09;
    /// m: cracks and gaps up to this width are bridged everywhere (seams between a scan's
    /// overlapping patches); a rim is a hole's only where the scan lies farther than half of it
    /// beyond. 0: the closing at holeSize acts everywhere (gaps under holeSize bridge too).
    /// 1.2 cm, two of the validation's 6 mm voxels: a narrower seam bridges fewer of the gaps
    /// between arm and trunk (docs/remesh.md).
    double seamSize = 0.012;
    double adaptivity = 0.0;
    bool closeBottom = true; ///< seal the lowest openings (soles on a removed floor) with a slab
    std::size_t maxVoxels = 60'000'000;
};

/// How closeByLevelSet's sealing held.
struct SealingReport {
    double seam = 0;         ///< m: the seam closing that held
    bool followsSkin = true; ///< the plugs stayed under the skin continued across their holes
    double skinP95 = 0;      ///< m: 95th percentile of the scan's distance to the seal (over half a voxel: it leaked)
};

/// \brief Closed surface of a scan that closes its holes and not the gaps between its parts.
///
/// A morphological closing at holeSize (dilate by holeSize/2, keep the outer boundary, erode
/// back) closes every hole but also bridges arm and trunk and the thighs wherever they are
/// closer than holeSize. So the closed solid is kept only as plugs: within holeSize/2 of the
/// scan's exposed rims (boundary edges with no surface just beyond them), no farther from
/// those rims than from the scan, as a hole's opening is, and under the skin at the nearest rim
/// continued across the hole (a second-order Monge patch fitted there), which a gap beside the
/// hole is not, even where the hole's side faces the gap. The scan with its plugs is closed
/// again at seamSize, which bridges only seams (and gaps narrower than it). A seal leaks where it is
/// not one body or leaves the skin behind (5% of the scan over half a voxel from it); then the
/// closing's whole solid near the rims is the plug, then both at seams 1.5 times wider, up to
/// holeSize. A point cloud (no rims to tell holes from gaps) gets the closing at holeSize alone, on
/// spheres of holeSize/2.
/// Throws RemeshError when a hole wider than holeSize stays open (pieces beside the body that
/// hold over 2% of the area, or an area over 1.8 times the scan's), when seamSize is neither 0
/// nor two voxels or more, or when the grid would be too large. `progress`, when set, hears of
/// each step.
/// \param scan     the cleaned scan (triangles or points), metres
/// \param options  voxel, hole and seam sizes (metres), adaptivity, bottom seal, voxel bound
/// \param progress hears of each step; empty: nobody does
/// \param sealing  receives how the sealing held: whether the plugs followed the skin, its seam
///        (seamSize, or 1.5 times wider per try up to holeSize) and the scan's distance to it
///        (skinP95 over half a voxel: every seal left the skin behind, this one least); untouched
///        without a sealing (seamSize 0, a point cloud)
/// \throw RemeshError also for an empty scan, a voxel not positive or a holeSize of two voxels or
///        less, or a dilated scan without an outer surface
/// \throw whatever `progress` throws to cancel
io::Mesh closeByLevelSet(const io::Mesh& scan, const ClosingOptions& options, const Progress& progress = {},
                         SealingReport* sealing = nullptr);

} // namespace soma::remesh
