#pragma once
/// \file scanner.h
/// \brief A virtual multi-head structured-light body scanner in the manner of the Breuckmann
/// bodySCAN: camera/projector heads on columns around the subject, ray-cast visibility on the
/// subject's level set (OpenVDB LevelSetRayIntersector), so holes come from real occlusion.
///
/// Each head sees a point only when both its camera and its projector (offset vertically by
/// `baseline`) see it at less than the grazing limit. Depth noise along the camera ray grows
/// from `noiseMin` (facing, near) to `noiseMax` (grazing, far) and is truncated at 3 SD. Each
/// head's range image is triangulated on its pixel grid; the patches are then moved by a small
/// per-head rigid registration error and concatenated, as a scanner's merge would leave them
/// (seams and duplicated layers where heads overlap). Outliers are pushed along their ray.
/// Gray levels: skin albedo times shading, dark round markers at the landmarks, a gray floor.
/// Everything is a pure function of the inputs and the seed.

#include "hw/subjects/subject.h"

#include <cstdint>
#include <vector>

namespace soma::hw {

struct ScannerParameters {
    int columns = 4;                                ///< around the subject, the first at 180/columns degrees
    std::vector<double> headHeights = {0.55, 1.40}; ///< m: one head per height on each column
    double columnDistance = 1.25;                   ///< m, from the subject's axis to the cameras
    double baseline = 0.20;                         ///< m, projector above the camera
    int imageWidth = 280, imageHeight = 520;        ///< pixels per range image
    double fieldOfViewDeg = 62;                     ///< vertical; horizontal follows the aspect
    double noiseMin = 0.2e-3, noiseMax = 1.4e-3;    ///< m, SD along the ray
    double grazingLimitDeg = 76;                    ///< no point beyond this angle of incidence
    double registrationTranslation = 0.25e-3;       ///< m, SD per axis of each head's offset
    double registrationRotationDeg = 0.02;          ///< SD of each head's rotation about the subject
    double outlierFraction = 4e-4;                  ///< of measured points
    double maxEdge = 0.012;                         ///< m: longer triangles are depth jumps, not surface
    bool floor = true;                              ///< a floor disc under the subject
    double floorRadius = 0.55;                      ///< m
    double skinGray = 0.62, markerGray = 0.12, floorGray = 0.35;
    double markerDiameter = 0.01; ///< m, dermographic-pen dots at the landmarks
    /// Merge defects, each a fraction of the merged scan's triangle count (0 turns one off); a
    /// seeded draw picks where. Defaults give a few hundred of each on the default scan.
    double badTriangleFraction = 3e-4;     ///< slivers, zero-area and repeated-index triangles on patch borders
    double nonManifoldFraction = 2e-4;     ///< a third triangle on an edge, reaching a point of an overlapping head
    double duplicateVertexFraction = 2e-4; ///< a vertex doubled in place, one of its triangles moved onto the copy
};

struct ScanHead {
    openvdb::Vec3d camera, projector, forward;
    double registrationBound = 0; ///< m: the most its registration error moves a point of this head
    std::size_t points = 0;
};

/// The scan mesh carries: positions, normals (from each range image), gray, labels (the head
/// index, or -1 for a floor point), and scalars "noise_sd" (m), "outlier" (1 for an added
/// outlier) and "floor" (1 on the floor).
struct Scan {
    io::Mesh mesh;
    std::vector<ScanHead> heads;
    std::size_t outliers = 0, floorPoints = 0;
    std::size_t badTriangles = 0, nonManifoldEdges = 0, duplicateVertices = 0; ///< the defects added
};

/// \brief Scans `subject`: every head's range image ray-cast on the subject's level set (built at
/// 3 mm from its mesh when absent), then noise, registration error, outliers and merge defects.
/// \param subject    the subject; its levelSet is filled in when null
/// \param parameters the scanner's layout (metres, degrees, pixels), noise and defect fractions
/// \param seed       seeds every random draw: the same inputs and seed give the same scan
/// \return the merged scan mesh (metres, z up), its heads and the counts of what was added
/// \throw std::invalid_argument for no column or head height, an image side outside 2-8192 pixels,
///        noise not 0 <= noiseMin <= noiseMax, columns 0.3 m or less from the axis, a defect
///        fraction outside 0-0.1, or (from subjectLevelSet) a subject mesh without triangles
Scan scanSubject(Subject& subject, const ScannerParameters& parameters, std::uint64_t seed);

/// Counts on a scan mesh: for the docs and the tests. Edges are those of triangles with three
/// distinct vertices.
struct ScanStatistics {
    std::size_t points = 0, triangles = 0, boundaryEdges = 0, boundaryLoops = 0, nonManifoldEdges = 0;
    /// Triangles with a repeated index, under 1e-12 m^2, or whose height over the longest edge is
    /// below 0.02 of it (slivers): the criteria of clean.scan's defaults.
    std::size_t degenerateTriangles = 0;
    std::size_t duplicateVertices = 0; ///< vertices at exactly the position of an earlier one
};
/// \brief Point, triangle, boundary, non-manifold, degenerate and duplicate counts of a scan mesh.
/// \param scan any triangle mesh (metres for the 1e-12 m^2 area criterion); an empty one counts 0
ScanStatistics scanStatistics(const io::Mesh& scan);

/// Distance from points to a triangle mesh, with a uniform hash grid of its triangles; exact
/// up to `reach` m, returns `reach` beyond it.
class MeshDistance {
public:
    /// \brief Hashes the triangles of `mesh` in cells of `reach`.
    /// \param mesh  the surface, metres; kept by reference, so it must outlive this object, and
    ///              it needs at least one vertex
    /// \param reach metres, > 0: the hash cell and the distance beyond which `reach` is returned
    MeshDistance(const io::Mesh& mesh, double reach);
    /// \brief The unsigned distance from p to the nearest triangle, metres.
    /// \param p world point, metres
    /// \return the distance, or `reach` where no triangle lies within it
    double operator()(const openvdb::Vec3d& p) const;
    /// \brief The same distance, negative when p lies behind the nearest triangle (inside a closed
    /// surface wound counter-clockwise seen from outside).
    /// \param p world point, metres
    /// \return the signed distance; `reach` (positive) where no triangle lies within it
    double signedDistance(const openvdb::Vec3d& p) const;

private:
    double nearest(const openvdb::Vec3d& p, openvdb::Vec3d& closest, std::int64_t& triangle) const;

    const io::Mesh& mesh_;
    double cell_;
    std::vector<std::vector<std::uint32_t>> buckets_;
    openvdb::Coord lo_, dims_;
};

/// \brief Which source-surface vertices have a scan point within `radius` m (by area weights the
/// uncovered part is the hole area).
/// \param truth  the source surface, metres
/// \param scan   the scan; only its points are used
/// \param radius metres, > 0 (it is also the hash cell)
/// \return one flag per vertex of `truth`, true where covered
std::vector<bool> coveredVertices(const io::Mesh& truth, const io::Mesh& scan, double radius);

} // namespace soma::hw
