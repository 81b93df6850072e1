#pragma once
/// \file remesh_common.h
/// \brief The two remeshing routes behind the `remesh` interface, graph-free:
/// remeshPoisson (CGAL Poisson indicator function contoured on a sparse OpenVDB band) and
/// remeshVdb (morphological closing of the scan's distance field). Both return a closed,
/// manifold, outward-wound triangle mesh with the per-vertex scalar `measured`:
/// 1 where the vertex lies within support_distance of the scan (measured skin), 0 where the
/// surface was invented to fill a hole.

#include "io/mesh.h"
#include "io/mesh_scalars.h"
#include "nodes/remesh/cgal_tools.h"
#include "nodes/remesh/fidelity.h"
#include "nodes/remesh/level_set_remesh.h"

#include <functional>
#include <string>
#include <vector>

namespace soma::remesh {

/// Name of the per-vertex scalar telling measured skin (1) from hole filling (0).
using io::kMeasuredScalar;

enum class NormalSource { Auto, Scan, Estimate };

struct FinishOptions {
    FidelityOptions fidelity; ///< support distance (measured skin) and the reach of fills
    double isotropicEdge = 0; ///< m; 0 keeps volumeToMesh's triangles
    int isotropicIterations = 3;
    bool checkSelfIntersections = true;
    /// A closed piece is kept when it is at least two voxels across along this many axes: 1 trims
    /// sub-voxel blobs; 2 also flat slivers (remesh.vdb's seam closing leaves some beside fingertips).
    int resolvedAxes = 1;
};

struct PoissonRemeshOptions {
    NormalSource normals = NormalSource::Auto;
    int normalNeighbours = 18; ///< k for jet fitting and MST orientation
    PoissonOptions solver;
    ContourOptions contour;
    double minPointDistance =
        0.0015; ///< m: drop points closer than this to a kept one (0: keep all; 1.5 mm halves the time, docs/remesh.md)
    double pointSpacing = 0;           ///< m: thin the oriented points to one per cell this size (0: keep all)
    std::size_t maxPoints = 2'000'000; ///< beyond: evenly subsampled (documented fallback)
    FinishOptions finish;
};

struct VdbRemeshOptions {
    ClosingOptions closing;
    FinishOptions finish;
};

struct RemeshResult {
    io::Mesh mesh;
    std::vector<std::string> warnings; ///< worth the user's attention
    std::vector<std::string> notes;    ///< how it went (normals used, solver iterations)
    std::size_t droppedComponents = 0; ///< closed pieces trimmed: no support in the scan, or under two voxels across
    double measuredFraction = 0;       ///< of the vertices
    RemeshQuality quality;             ///< distances both ways, fill, holes (fidelity.h)
};

/// \brief remesh.poisson: oriented points (orientedScanPoints), thinned, the Poisson function
/// contoured on a sparse band, moved onto its zero, then finishSurface.
/// \param scan     the cleaned scan (triangles or points), metres
/// \param options  normals, thinning, solver, contouring and finishing settings
/// \param progress hears of each step; empty: nobody does
/// \throw RemeshError for an empty scan, a coarse lattice over contour.maxSamples, and as
///        orientedScanPoints, PoissonFunction, contourImplicit and finishSurface
/// \throw whatever `progress` throws to cancel
RemeshResult remeshPoisson(const io::Mesh& scan, const PoissonRemeshOptions& options, const Progress& progress = {});
/// \brief remesh.vdb: closeByLevelSet, then finishSurface (pieces kept when two voxels across along
/// two axes).
/// \param scan     the cleaned scan (triangles or points), metres
/// \param options  closing and finishing settings
/// \param progress hears of each step; empty: nobody does
/// \throw RemeshError as closeByLevelSet and finishSurface
/// \throw whatever `progress` throws to cancel
RemeshResult remeshVdb(const io::Mesh& scan, const VdbRemeshOptions& options, const Progress& progress = {});

/// \brief Oriented input points for Poisson: the scan's normals, its triangles' (area-weighted, from
/// their winding, plus points on a `sampleSpacing` grid inside triangles longer than two of it;
/// 0: none) or estimated ones (jet + MST) when it has neither or `source` asks.
/// \param scan          the scan, metres
/// \param source        Auto (the scan's when it has them), Scan, or Estimate
/// \param neighbours    k for estimated normals
/// \param notes         receives one line on which normals were used
/// \param sampleSpacing metres; 0: no points inside triangles
/// \throw RemeshError for Scan on a scan with neither normals nor triangles, or as estimateNormals
OrientedPoints orientedScanPoints(const io::Mesh& scan, NormalSource source, int neighbours,
                                  std::vector<std::string>& notes, double sampleSpacing = 0);

/// \brief Greedy Poisson-disk thinning in scan order: a point is dropped when an earlier kept point lies
/// within `distance` m (up to its 12 nearest). Near-coincident points (overlapping heads, doubled
/// layers, noise) make the Delaunay refinement of CGAL's Poisson add many Steiner points while
/// adding no shape at the contouring voxel. 0 keeps every point.
/// \param input    oriented points, metres
/// \param distance metres; 0 keeps every point
OrientedPoints thinCloserThan(const OrientedPoints& input, double distance);

/// \brief Drops closed components with no vertex near the scan or under two `voxel`s across, flags
/// `measured`, optionally remeshes isotropically, checks the promises of the interface and the
/// fidelity to the scan (fidelity.h; throws RemeshError).
/// \param surface the contoured surface, metres (turned outward here when wound inward)
/// \param scan    the scan it was made from
/// \param options support distance, isotropic remeshing, self-intersection check, resolved axes
/// \param voxel   the contouring voxel, metres: pieces under two of it across are dropped
/// \throw RemeshError for an empty surface, nothing supported left, a surface not closed and
///        manifold or one that intersects itself, or as assessFidelity and isotropicRemesh
RemeshResult finishSurface(io::Mesh surface, const io::Mesh& scan, const FinishOptions& options, double voxel);

} // namespace soma::remesh
