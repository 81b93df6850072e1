#pragma once
/// \file sections.h
/// \brief Planar sections of a triangle mesh as 2D loops, and the 2D polygon tools the body
/// segmentation and the trunk profiles measure them with (chords, hulls, clipping).
/// Shared by nodes/segment and nodes/measure.

#include "io/mesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace soma::segment {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

inline Vec3 toVec3(const io::Vec3f& p) { return {p[0], p[1], p[2]}; }
inline io::Vec3f toVec3f(const Vec3& p) { return {float(p.x()), float(p.y()), float(p.z())}; }

/// One connected curve of a section, in the plane's (u, v) coordinates (m).
struct SectionLoop {
    std::vector<Vec2> points;
    std::vector<std::int32_t> labels; ///< per point: the label of the crossed edge's nearer end (empty if unlabelled)
    std::vector<float> measured;      ///< per point: the mesh's "measured" scalar along the edge (remesh: 1 skin, 0 fill; empty if none)
    bool closed = true;               ///< false where the mesh has a hole the plane passes through

    double area() const;      ///< |shoelace|, m^2
    double perimeter() const; ///< m, along the loop
    Vec2 centroid() const;    ///< area centroid (point mean when degenerate)
    bool contains(const Vec2& p) const; ///< even-odd test
};

/// Slices one mesh by the planes dot(p, normal) = height for many heights. Triangles are
/// bucketed by height once, so each section costs time proportional to what it cuts.
class MeshSlicer {
public:
    /// `u`, `v`: orthonormal in-plane axes; (u, v, normal) should be right-handed.
    MeshSlicer(const io::Mesh& mesh, const Vec3& normal, const Vec3& u, const Vec3& v, double bucket = 0.002);
    std::vector<SectionLoop> section(double height) const;
    double minHeight() const { return min_; }
    double maxHeight() const { return max_; }
    const Vec3& normal() const { return n_; }
    /// The 3D point of plane coordinates (u, v) at `height`.
    Vec3 point(const Vec2& uv, double height) const { return u_ * uv.x() + v_ * uv.y() + n_ * height; }
    Vec2 project(const Vec3& p) const { return {p.dot(u_), p.dot(v_)}; }

private:
    const io::Mesh& mesh_;
    Vec3 n_, u_, v_;
    std::vector<double> heights_; ///< per vertex
    double min_ = 0, max_ = 0, bucket_;
    std::vector<std::vector<std::uint32_t>> buckets_;
};

/// Total length inside `loops` of the line through `p` along unit `dir` (even-odd per loop);
/// `interval`, when given, receives the [t0, t1] (along dir, from p) of the piece holding p, or
/// stays empty ({0, 0}) when p is outside.
double chordLength(const std::vector<SectionLoop>& loops, const Vec2& p, const Vec2& dir, Vec2* interval = nullptr);

/// Where the line through p along unit dir first enters and last leaves the closed loops, as
/// offsets along dir from p, with the loops' `measured` value there (1 when they carry none).
struct ChordEnds {
    double first = 0, last = 0;
    float measuredFirst = 1, measuredLast = 1;
};
std::optional<ChordEnds> outerChord(const std::vector<SectionLoop>& loops, const Vec2& p, const Vec2& dir);

/// Chord lengths along v of the lines u = u0 + i * du, i in [0, n): the "thickness" of the
/// section across u. Cost: proportional to the loops' points plus n.
std::vector<double> thicknessAcross(const std::vector<SectionLoop>& loops, double u0, double du, int n);

/// Length of a closed polygon: what a tape around geometry::convexHull's corners reads.
double closedPerimeter(const std::vector<Vec2>& polygon);
double polygonArea(const std::vector<Vec2>& polygon); ///< |shoelace|
Vec2 polygonCentroid(const std::vector<Vec2>& polygon);
/// The part of `polygon` where dot(p, normal) <= offset (Sutherland-Hodgman).
std::vector<Vec2> clipHalfPlane(const std::vector<Vec2>& polygon, const Vec2& normal, double offset);
/// Area centroids of the two parts of `polygon` cut by the line through `point` perpendicular
/// to `across`: {the part `across` points into, the other}; nullopt when either part is empty.
std::optional<std::pair<Vec2, Vec2>> centroidsAcross(const std::vector<Vec2>& polygon, const Vec2& point, const Vec2& across);

} // namespace soma::segment
