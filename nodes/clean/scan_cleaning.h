#pragma once
/// \file scan_cleaning.h
/// \brief cleanScan: removes what a body scanner captures besides the skin (floor, outliers,
/// floating fragments, doubled layers) and repairs what remeshing and measuring cannot take
/// (duplicate vertices, degenerate and needle triangles, non-manifold edges and vertices),
/// reporting every removal with counts and area.
///
/// Steps, in this order (each one sees the result of the previous):
///  1. weld      vertices closer than weld_tolerance (scanner seams, STL soups)
///  2. degenerate triangles with a repeated index or zero area; needles (shortest edge below
///               needle_ratio x longest) are collapsed onto their short edge, not cut out
///  3. duplicate triangles (same three vertices)
///  4. non-manifold edges: on an edge of three or more triangles two are kept, those best
///               connected to the rest of the surface (then the larger)
///  5. orientation: winding made to agree within each piece, then each piece turned outward by
///               ray visibility (orientation.h); before the floor, whose patches an export may
///               have wound inward together with the feet
///  6. floor     plane fitted by RANSAC to upward-facing points in the bottom slab (and to
///               down-facing ones of pieces lying in the slab entirely), then every point under
///               it, and on it (within floor_tolerance) unless it faces down in a piece that rises
///               off the floor (soles), is removed
///  7. outliers  statistical (mean k-NN distance above mean + sigma x std) and radius based
///               (fewer than radius_neighbours within outlier_radius, by default 3 x the scan's
///               median spacing and at least 1 cm)
///  8. layers    a component whose vertices lie, for the most part, within layer_distance of a
///               larger component is a doubled layer (registration seams, overlapping patches):
///               its vertices within layer_distance go, its uncovered rest stays
///  9. small components (fewer vertices than min_component_fraction x the largest)
/// 10. non-manifold vertices (several triangle fans meeting at a point) are split, one copy per fan
/// 11. optional feature-preserving denoising (bilateral filter along vertex normals)
///
/// Steps 7 and 9 never take more than max_removed_share of the area (they remove nothing and
/// warn instead), and step 9 keeps fragments larger than max_fragment_share (a detached hand).

#include "io/mesh.h"

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace soma::clean {

/// Thrown for input that cannot be cleaned (empty, nothing left, implausible size).
class CleanError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct CleanOptions {
    double weldTolerance = 1e-5;    ///< m
    double needleRatio = 0.02;      ///< shortest / longest edge below this: a needle
    double minTriangleArea = 1e-12; ///< m^2; below: degenerate
    bool removeFloor = true;
    double floorSearchHeight = 0.15;    ///< m above the lowest point where the floor is looked for
    double floorTolerance = 0.005;      ///< m: plane inlier distance
    double floorMaxTiltDeg = 15;        ///< floor normal within this angle of +z
    std::size_t floorMinPoints = 50;    ///< fewer inliers: no floor
    double floorMinArea = 0.05;         ///< m^2: inliers' horizontal bounding area needed to call it a floor
    std::size_t outlierNeighbours = 8;  ///< k for the statistical test
    double outlierSigma = 3.0;          ///< standard deviations above the mean k-NN distance
    double outlierRadius = 0;           ///< m; 0: radiusSpacings x the scan's median spacing, at least minOutlierRadius
    double radiusSpacings = 3;          ///< the automatic outlier radius, in median spacings
    double minOutlierRadius = 0.01;     ///< m
    std::size_t radiusNeighbours = 3;   ///< minimum neighbours within outlierRadius
    double layerDistance = 0.002;       ///< m
    double layerFraction = 0.8;         ///< share of a component's vertices near another one
    double minComponentFraction = 0.01; ///< of the largest component's vertex count
    /// An outlier or fragment step that would remove more than this share of the scan's area (of
    /// its points, for a cloud) removes nothing and warns: outliers are few, a step that takes a
    /// limb is set for another scan (a sparse export read with a dense scan's radius).
    double maxRemovedShare = 0.03;
    /// A fragment with more than this share of the scan's area (a detached hand is about 2%) is
    /// kept, with a warning.
    double maxFragmentShare = 0.005;
    bool orient = true;            ///< step 5
    int denoiseIterations = 0;     ///< 0: off
    double denoiseFeatureDeg = 30; ///< normals differing more than this are not averaged across
    /// Checks that the mesh is body sized (0.3-2.6 m): catches wrong units before any work.
    bool expectBody = true;
    unsigned seed = 1; ///< RANSAC
};

/// One line of the report: what a step removed (or changed).
struct CleanStep {
    std::string step;
    std::size_t vertices = 0;  ///< removed (or, for weld/split/collapse, merged or added)
    std::size_t triangles = 0; ///< removed
    double area = 0;           ///< m^2 of removed triangles
    std::string note;
};

struct CleanResult {
    io::Mesh mesh;
    std::vector<CleanStep> steps;
    std::vector<std::string> warnings; ///< steps that kept what they would have removed, and why
    double spacing = 0;                ///< m: the scan's median edge (median nearest-point distance for a cloud)
    bool floorFound = false;
    std::array<double, 4> floorPlane{0, 0, 1, 0}; ///< n.x + d = 0, n up, metres
};

/// \brief Cleans a scan (a triangle mesh, or a point cloud: then only floor and outliers apply).
/// `progress` gets fractions in [0, 1] and may throw to cancel. Throws CleanError for an empty
/// input, a non body-sized one when expectBody, or when nothing is left.
/// \param scan     the scan, metres, z up
/// \param options  the steps' switches and thresholds (metres, degrees)
/// \param progress called with the fraction done and the next step's name; empty: not called
/// \return the cleaned mesh, one report line per step, warnings, spacing and floor plane
/// \throw CleanError for a scan without vertices, one whose largest extent is outside 0.3-2.6 m
///        (when expectBody), or a step after which no vertex (or, for a mesh, no triangle) is left
/// \throw whatever `progress` throws to cancel
CleanResult cleanScan(const io::Mesh& scan, const CleanOptions& options,
                      const std::function<void(double, const std::string&)>& progress = {});

} // namespace soma::clean
