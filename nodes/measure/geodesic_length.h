#pragma once
/// \file geodesic_length.h
/// \brief Surface lengths along geodesic paths through landmarks, as a tape laid on the skin
/// takes them: the thesis's hole-jumping distance map for raw (holed) scans, and CGAL's heat
/// method and exact shortest paths for watertight meshes. Graph-free. Metres.

#include "io/mesh.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace soma::measure {

using Point = std::array<double, 3>;

enum class GeodesicMethod {
    DistanceMap, ///< Dijkstra on vertices + Steiner points, jumping straight across holes (thesis); any mesh
    Heat,        ///< CGAL Heat_method_3 (intrinsic Delaunay), watertight meshes; fast, ~1-5% error
    Exact,       ///< CGAL Surface_mesh_shortest_path (Chen-Han / MMP), exact on the polyhedron; slow
};

/// \brief The method a name stands for.
/// "distance_map", "heat", "exact"; throws std::invalid_argument naming the accepted values.
/// \param name "distance_map", "heat" or "exact" (case-sensitive)
/// \throw std::invalid_argument for any other name
GeodesicMethod geodesicMethodFromName(const std::string& name);
/// \brief The method's name, as geodesicMethodFromName reads it.
/// \param method any method
std::string geodesicMethodName(GeodesicMethod method);

struct GeodesicOptions {
    GeodesicMethod method = GeodesicMethod::DistanceMap; ///< the most accurate per second (docs/anthropometry.md)
    int steinerPoints = 5;           ///< DistanceMap: extra nodes per edge (0: the edge graph, ~6% long; 5: ~0.2%)
    bool jumpHoles = true;           ///< DistanceMap: border points jump straight across their contour
    double maxJump = 0.15;           ///< m: DistanceMap: longest jump across a contour (a scanner hole,
                                     ///< not a patch outline whose chord would cut through the body)
    double seamGap = 0.012;          ///< m: DistanceMap: border points also step to other contours this
                                     ///< close (cracks between scanner patches; not bridged); 0: never
    double maxSnapDistance = 0.10;   ///< m: a landmark farther than this from the surface is refused
    double holeSnapDistance = 0.005; ///< m: a landmark farther than this lies in a hole: its snap is bridged
                                     ///< (above remeshing offsets and marker errors, ~1 mm)
};

/// A path over the surface, as a polyline with, per point, the `measured` value (1 skin, 0 hole
/// filling, interpolated; 1 everywhere when the mesh has no such scalar), and per segment whether
/// it leaves the surface (a jump across a hole, or the step from a landmark in a hole to the mesh).
struct SurfacePath {
    std::vector<Point> points;
    std::vector<double> measured;
    std::vector<bool> offSurface; ///< points.size() - 1 entries
    double length = 0;            ///< m: the method's distance (Heat: the field, not the polyline)
    double bridgedLength = 0;     ///< m: off-surface segments + the parts over filled surface
    std::string error;            ///< "" when the path was found
};

/// \brief The geodesic path from via[0] through via[1], ... to via.back() (at least two points; each
/// projected on the nearest surface point). The path of each leg is the shortest by `options.method`.
/// Errors (a landmark off the surface, an unreachable leg, a non-triangle input) come back in
/// `error`; nothing throws for bad data.
/// `names` (one per via point, optional) name the points in errors.
/// \param mesh    a triangle mesh, metres; its `measured` scalar, when present, marks hole filling
/// \param via     the landmarks, metres, at least two
/// \param options the method and its settings, the snap distances
/// \param names   one per via point; missing ones are called "path point N"
/// \return the path; error set (and no points) when it could not be found; CGAL's errors (a
///         non-manifold mesh for Heat or Exact) are caught and come back there too
SurfacePath geodesicPath(const io::Mesh& mesh, const std::vector<Point>& via, const GeodesicOptions& options = {},
                         const std::vector<std::string>& names = {});

/// \brief Length of a polyline over hole filling: the fraction of each segment where the linearly
/// interpolated `measured` is below 0.5, plus every off-surface segment in full. m.
/// \param points     the polyline, metres
/// \param measured   one value per point (1 skin, 0 filling)
/// \param offSurface one flag per segment; a shorter vector leaves the rest on the surface
double bridgedLengthOf(const std::vector<Point>& points, const std::vector<double>& measured,
                       const std::vector<bool>& offSurface);

} // namespace soma::measure
