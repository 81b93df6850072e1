#pragma once
/// \file scan_export.h
/// \brief What scanner software does to a surface when it exports it, applied to a closed mesh
/// with known truth: holes where the heads saw nothing, the surface in unwelded patches (one per
/// head or per registration group), some patches wound the other way, normals dropped, and the
/// file written in another unit and up axis. The damaged copy and its source make a test pair:
/// the file route must give back the source, or say why it cannot.

#include "io/mesh.h"
#include "io/mesh_io.h"

#include <cstdint>

namespace soma::hw {

struct ExportDefects {
    /// Decimate the surface to this many vertices before the rest, as scanner software's export
    /// mode does (geometry::decimate: OpenMesh's quadric decimation); 0 keeps every vertex.
    std::size_t vertices = 0;
    int holes = 0;                ///< holes cut, centred on surface points drawn by area
    double holeRadiusMin = 0.005; ///< m: each hole's radius is drawn log-uniformly in [min, max]
    double holeRadiusMax = 0.15;  ///< m (0.15: holes up to 30 cm across)
    int patches = 1;              ///< unwelded patches (Voronoi cells of random surface seeds)
    double flippedShare = 0;      ///< share of the patches wound inward (rounded down, at least one if > 0)
    bool seamGaps = false;        ///< drop the triangles along patch borders, so patches are apart (components)
    bool keepNormals = false;     ///< false: the export has no normals, as most OBJ/STL exports
    /// Only the triangles whose centroid lies within this band of the height (fractions from the
    /// lowest point): {0.45, 1} keeps the upper body, {0, 0.5} the legs.
    double keepFrom = 0, keepTo = 1;
};

struct ExportedScan {
    io::Mesh mesh;                ///< metres, z up
    double largestHoleRadius = 0; ///< m, of the holes cut
    std::size_t flippedPatches = 0;
};

/// \brief The damaged export of a closed `surface` (metres, z up).
/// \param surface the closed surface to damage
/// \param defects what to do to it (all defaults: an undamaged copy without normals)
/// \param seed draws the holes, the patch seeds and which patches flip
/// \throw std::invalid_argument as geometry::decimate, when defects.vertices is set
ExportedScan exportScan(const io::Mesh& surface, const ExportDefects& defects, std::uint64_t seed);

/// \brief `mesh` (metres, z up) in a file's frame: divided by the unit's metres and turned so
/// that the body's up is the file's `up`, the inverse of what the readers undo.
/// \param mesh  metres, z up (taken by value and returned changed)
/// \param up    the file's up axis (Z, Auto: not turned)
/// \param units the file's unit (mm, cm, dm or m)
/// \throw io::MeshIoError for LengthUnit::Auto (io::metresPer)
io::Mesh toFileFrame(io::Mesh mesh, io::UpAxis up, io::LengthUnit units);

} // namespace soma::hw
