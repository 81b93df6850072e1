#pragma once
/// \file marker_detection.h
/// \brief Dark skin markers (dermographic-pen dots) found in a scan's gray levels: one 3D point
/// per marker on the surface. Graph-free, so tests and other tools can use it directly.
///
/// A vertex is dark when its gray is below `darkRatio` times the local skin tone (the median
/// gray of the non-dark vertices in an annulus around it), so shading, which scales marker and
/// skin alike, does not matter. Dark vertices joined by mesh edges form one observation; its
/// centre is the area-weighted centroid of the triangles clipped at the iso level halfway
/// between the marker's and the skin's gray (linear interpolation along edges), which is
/// sub-pixel. Observations of the same marker by several scanner heads (separate patches,
/// seams) are merged when their centres are closer than `mergeDistance`; the merged centre is
/// projected on the nearest observed triangle (a flat centroid of a curved dot lies inside).

#include "io/mesh.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace soma::landmarks {

struct MarkerParameters {
    double darkRatio = 0.5;        ///< dark: gray < darkRatio x local skin tone
    double toneInner = 0.012;      ///< m: the skin-tone annulus starts beyond the marker ...
    double toneOuter = 0.030;      ///< m: ... and ends here
    double markerDiameter = 0.010; ///< m: expected dot size, for the area checks
    double mergeDistance = 0.0075; ///< m: observations closer than this are one marker
    double minAreaFraction = 0.15; ///< of the expected dot area: smaller is noise
    double maxAreaFraction = 3.0;  ///< of the expected dot area: larger is flagged "merged"
    double floorHeight = 0.005;    ///< m: vertices below (and the scan's "floor" scalar) are never markers
};

struct Marker {
    std::array<double, 3> position{}; ///< m, on the surface
    double area = 0;                  ///< m^2, largest single-view area of the dot
    double contrast = 0;              ///< 1 - marker gray / skin tone (0.8 for the virtual pen)
    std::size_t views = 0;            ///< observations merged (scanner patches)
    std::size_t vertices = 0;         ///< dark vertices over all views
    bool merged = false;              ///< area too large for one dot: two markers touching, or a dark patch
};

struct MarkerDetection {
    std::vector<Marker> markers;
    std::size_t rejectedSmall = 0; ///< observations below the minimum area (gray noise)
};

/// \brief The dark markers of a scan, each projected on the surface (see the file's comment).
/// Throws std::invalid_argument when the mesh has no gray levels or no triangles.
/// \param scan       a triangulated scan with gray levels, metres, z up
/// \param parameters darkness ratio, annulus and dot sizes (metres), area fractions, floor height
/// \throw std::invalid_argument when the mesh has no gray levels or no triangles
MarkerDetection detectMarkers(const io::Mesh& scan, const MarkerParameters& parameters = {});

} // namespace soma::landmarks
