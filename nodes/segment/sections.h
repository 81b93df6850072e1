#pragma once
/// \file sections.h
/// \brief Planar sections of a triangle mesh as 2D loops, and the 2D polygon tools the body
/// segmentation and the trunk profiles measure them with (chords, hulls, clipping).
/// Shared by nodes/segment and nodes/measure.

#include "geometry/vec3.h"
#include "io/mesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace soma::segment {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// \brief A mesh position in double precision (geometry::toEigen).
/// \param p a position
inline Vec3 toVec3(const io::Vec3f& p) { return geometry::toEigen(p); }
using geometry::toVec3f; ///< a point in the mesh's single precision (geometry/vec3.h)

/// One connected curve of a section, in the plane's (u, v) coordinates (m).
struct SectionLoop {
    std::vector<Vec2> points;
    std::vector<std::int32_t> labels; ///< per point: the label of the crossed edge's nearer end (empty if unlabelled)
    std::vector<float>
        measured; ///< per point: the mesh's "measured" scalar along the edge (remesh: 1 skin, 0 fill; empty if none)
    bool closed = true; ///< false where the mesh has a hole the plane passes through

    /// \brief The enclosed area.
    double area() const; ///< |shoelace|, m^2; 0 for an open loop
    /// \brief The length; an open loop's gap between its ends is not counted.
    double perimeter() const; ///< m, along the loop
    /// \brief The area centroid, plane coordinates (m).
    Vec2 centroid() const; ///< area centroid (point mean when degenerate)
    /// \brief Whether p lies inside the loop.
    /// \param p plane coordinates, m
    bool contains(const Vec2& p) const; ///< even-odd test
};

/// Slices one mesh by the planes dot(p, normal) = height for many heights. Triangles are
/// bucketed by height once, so each section costs time proportional to what it cuts.
class MeshSlicer {
public:
    /// \brief Buckets the triangles of `mesh` by height along `normal`.
    /// `u`, `v`: orthonormal in-plane axes; (u, v, normal) should be right-handed.
    /// \param mesh   the mesh, metres; kept by reference, so it must outlive the slicer
    /// \param normal the planes' normal (normalised here)
    /// \param u      the first in-plane axis (normalised here)
    /// \param v      the second in-plane axis (normalised here)
    /// \param bucket the height of a triangle bucket, metres, > 0
    MeshSlicer(const io::Mesh& mesh, const Vec3& normal, const Vec3& u, const Vec3& v, double bucket = 0.002);
    /// \brief The section by the plane dot(p, normal) = height, as loops in (u, v).
    /// \param height metres along the normal
    /// \return the loops (labels and `measured` filled when the mesh has them); none outside
    ///         [minHeight, maxHeight]
    std::vector<SectionLoop> section(double height) const;
    /// \brief The lowest vertex height along the normal, m (0 for a mesh without vertices).
    double minHeight() const { return min_; }
    /// \brief The highest vertex height along the normal, m (0 for a mesh without vertices).
    double maxHeight() const { return max_; }
    /// \brief The unit normal of the planes.
    const Vec3& normal() const { return n_; }
    /// \brief The 3D point of plane coordinates (u, v) at `height`.
    /// \param uv     plane coordinates, m
    /// \param height m along the normal
    Vec3 point(const Vec2& uv, double height) const { return u_ * uv.x() + v_ * uv.y() + n_ * height; }
    /// \brief The plane coordinates (u, v) of a 3D point (its height dropped).
    /// \param p a point, metres
    Vec2 project(const Vec3& p) const { return {p.dot(u_), p.dot(v_)}; }

private:
    const io::Mesh& mesh_;
    Vec3 n_, u_, v_;
    std::vector<double> heights_; ///< per vertex
    double min_ = 0, max_ = 0, bucket_;
    std::vector<std::vector<std::uint32_t>> buckets_;
};

/// \brief Total length inside `loops` of the line through `p` along unit `dir` (even-odd per loop;
/// open loops are skipped); `interval`, when given, receives the [t0, t1] (along dir, from p) of
/// the piece holding p, or stays empty ({0, 0}) when p is outside.
/// \param loops    a section
/// \param p        a point on the line, plane coordinates (m)
/// \param dir      the line's unit direction
/// \param interval receives the piece holding p when not null
/// \return the length, metres; 0 when the line misses
double chordLength(const std::vector<SectionLoop>& loops, const Vec2& p, const Vec2& dir, Vec2* interval = nullptr);

/// Where the line through p along unit dir first enters and last leaves the closed loops, as
/// offsets along dir from p, with the loops' `measured` value there (1 when they carry none).
struct ChordEnds {
    double first = 0, last = 0;
    float measuredFirst = 1, measuredLast = 1;
};
/// \brief The outermost crossings of the line through p along unit dir with the closed loops.
/// \param loops a section; open loops are skipped
/// \param p     a point on the line, plane coordinates (m)
/// \param dir   the line's unit direction
/// \return the ends, or nullopt when the line crosses no closed loop
std::optional<ChordEnds> outerChord(const std::vector<SectionLoop>& loops, const Vec2& p, const Vec2& dir);

/// \brief Chord lengths along v of the lines u = u0 + i * du, i in [0, n): the "thickness" of the
/// section across u (closed loops only). Cost: proportional to the loops' points plus n.
/// \param loops a section
/// \param u0    the first line's u, metres
/// \param du    the spacing of the lines, metres, > 0
/// \param n     the number of lines; negative counts as 0
/// \return n lengths, metres
std::vector<double> thicknessAcross(const std::vector<SectionLoop>& loops, double u0, double du, int n);

/// \brief Length of a closed polygon: what a tape around geometry::convexHull's corners reads.
/// \param polygon the corners, in order; fewer than two: 0
double closedPerimeter(const std::vector<Vec2>& polygon);
/// \brief The polygon's area, in the square of its unit.
/// \param polygon the corners, in order (either winding)
double polygonArea(const std::vector<Vec2>& polygon); ///< |shoelace|
/// \brief The polygon's area centroid; the mean of its corners when its area is under 1e-14
/// (the origin for no corners).
/// \param polygon the corners, in order
Vec2 polygonCentroid(const std::vector<Vec2>& polygon);
/// \brief The part of `polygon` where dot(p, normal) <= offset (Sutherland-Hodgman).
/// \param polygon a convex or concave polygon, corners in order
/// \param normal  the half-plane's outward normal (need not be unit: offset is in its scale)
/// \param offset  the boundary's dot(p, normal)
/// \return the clipped corners; empty when nothing is left
std::vector<Vec2> clipHalfPlane(const std::vector<Vec2>& polygon, const Vec2& normal, double offset);
/// \brief Area centroids of the two parts of `polygon` cut by the line through `point` perpendicular
/// to `across`: {the part `across` points into, the other}; nullopt when either part is empty.
/// \param polygon the corners, in order
/// \param point   a point on the cutting line
/// \param across  the line's normal
std::optional<std::pair<Vec2, Vec2>> centroidsAcross(const std::vector<Vec2>& polygon, const Vec2& point,
                                                     const Vec2& across);

} // namespace soma::segment
