#pragma once
/// \file standard_measures.h
/// \brief Landmark-based anthropometric measurement kinds (thesis Experiment 1, BodyMeasure:
/// height from the floor, distances, breadths, girths as a tape takes them), and the thesis's
/// Table 1 list built from them. Graph-free. Metres, z up, floor at z = 0.

#include "io/mesh.h"
#include "nodes/measure/geodesic_length.h"

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace soma::measure {

using Point = std::array<double, 3>;

// ---- kinds -------------------------------------------------------------------------------

/// \brief The height of p above the floor.
/// \param p a point, metres
double heightAboveFloor(const Point& p); ///< m: z, the floor being z = 0
/// \brief The straight distance between a and b.
/// \param a a point, metres
/// \param b a point, metres
double distanceBetween(const Point& a, const Point& b); ///< m
/// \brief m: |(b - a) . axis| with axis normalised (a caliper's jaws held along `axis`).
/// \param a    the first jaw's point, metres
/// \param b    the second jaw's point, metres
/// \param axis the caliper's direction, any length but zero
double projectedBreadth(const Point& a, const Point& b, const Point& axis);

/// The plane of a tape: through `point`, normal `normal` (unit or not).
struct SectionPlane {
    Point point{}, normal{0, 0, 1};
};
/// \brief The normal of a floor-parallel plane (+z) tilted by `degrees` about `hinge` (e.g. the
/// transverse axis tilts the front of the tape down for positive angles).
/// \param hinge   the tilt axis; its z is dropped, so it must not be vertical
/// \param degrees the tilt; 0 gives (0, 0, 1)
/// \return a unit normal
Point tiltedNormal(const Point& hinge, double degrees);

struct Section {
    std::vector<Point> loop; ///< the chosen cluster's points (m), in the plane
    std::vector<Point> hull; ///< its convex hull, closed polygon order (m)
    double girth = 0;        ///< m: hull perimeter, what a tape reads
    double largestGap = 0;   ///< m: longest hull edge with no section point near it (a bridged hole)
    double filledLength = 0; ///< m: length of the section loop over hole filling (`measured` < 0.5)
    double refitShift = 0;   ///< m: HoleModel::Ellipse: the largest move of a filled point onto the ellipse
};

/// How a single-part section crosses a hole the remesh filled. A scanner does not see the skin of
/// a limb that faces the trunk or the other limb, and the fill it gets there is flatter than the
/// limb (a tape read on it is mm short: docs/anthropometry.md).
enum class HoleModel {
    Fill,    ///< the remesh's fill as it is
    Ellipse, ///< filled points moved, along the ray from the centre, onto the ellipse fitted to the measured skin
};

/// \brief Plane section of `mesh`, keeping only crossings whose edge's nearer end carries one of
/// `parts` (all when empty), clustered by single linkage at `gap` m (so holes in a raw scan do not
/// split a loop but the two legs stay apart); the cluster nearest `plane.point` is taken unless
/// `allClusters`, then the hull perimeter in the plane. nullopt when the plane misses.
/// On a closed loop that several parts share, each end of a part's run moves to the skin's crease
/// (the sharpest concave turn on measured skin within 25 mm along the loop, when it turns by over
/// 30 degrees), and gaps between its runs under 1 cm, or up to 8 cm with no crease at either end,
/// are its own; with HoleModel::Ellipse a single cluster also takes the fill beyond its ends.
/// With HoleModel::Ellipse and a `measured` scalar, a single cluster's filled points are refitted
/// when its measured skin fits an ellipse (see fitEllipse; the fill is kept otherwise).
/// \param mesh        a triangle mesh, metres; labels needed when `parts` is not empty
/// \param plane       the tape's plane
/// \param parts       io::Mesh::labels values kept; empty: every edge
/// \param allClusters take every cluster (the hip's two buttocks) instead of the nearest one
/// \param gap         single-linkage distance of the clusters, metres
/// \param holes       how a single cluster crosses filled surface
std::optional<Section> sectionThrough(const io::Mesh& mesh, const SectionPlane& plane, const std::vector<int>& parts,
                                      bool allClusters = false, double gap = 0.02, HoleModel holes = HoleModel::Fill);

using Point2 = std::array<double, 2>;
/// An ellipse in a plane: centre, semi-axes a >= b and the angle of the a axis (radians).
struct Ellipse {
    Point2 centre{};
    double a = 0, b = 0, angle = 0;
    /// \brief The point of the ellipse on the ray from the centre through `p`.
    /// \param p a plane point other than the centre
    Point2 alongRay(const Point2& p) const;
};
/// \brief Direct least-squares ellipse fit (Fitzgibbon, Pilu and Fisher 1999, in Halir and Flusser's
/// numerically stable form: ellipse-specific, no iteration). nullopt for fewer than 6 points or
/// points no ellipse fits (a line, a hyperbola's arms). Exact on points of an ellipse.
/// \param points plane points, metres
std::optional<Ellipse> fitEllipse(const std::vector<Point2>& points);

/// \brief Width of a section along `axis` (projected extent of its hull), m.
/// \param section a section (sectionThrough); an empty hull gives 0
/// \param axis    the direction, any length but zero
double sectionExtent(const Section& section, const Point& axis);

// ---- the Table 1 list ----------------------------------------------------------------------

enum class Kind {
    Height,
    Distance,
    Breadth,
    Girth,
    MinGirth,
    MaxGirth,
    SectionBreadth,
    SurfaceLength
}; ///< SurfaceLength: geodesic path over the skin at -> via... -> to

/// A point from landmarks: `a`, or a + t (b - a) when `b` is set (midpoints, levels between).
struct PointSpec {
    /// \brief The point `first`, or first + fraction (second - first) when `second` is set.
    /// \param first    a landmark name
    /// \param second   a second landmark name; empty: the point is `first` itself
    /// \param fraction t, 0 at `first`, 1 at `second`
    PointSpec(std::string first = {}, std::string second = {}, double fraction = 0)
        : a(std::move(first)), b(std::move(second)), t(fraction) {}
    std::string a, b;
    double t = 0;
};

struct Definition {
    std::string id;     ///< e.g. "arm_girth_relaxed"
    std::string table1; ///< the thesis's Table 1 name
    Kind kind = Kind::Distance;
    std::string group;               ///< "circumference", "length", "width"
    PointSpec at, to;                ///< at: the point (or first end), to: the second end
    std::string axis;                ///< Breadth/SectionBreadth: "transverse", "ap", "up"
    std::string normal;              ///< sections: "floor", or "line": perpendicular to the skeletal line `line`
    std::array<std::string, 2> line; ///< two landmarks along a limb (acromion -> elbow ...)
    std::vector<int> parts;          ///< io::Mesh::labels values (hw::BodyPart) the section may use
    bool allClusters = false;        ///< hip: the tape spans both buttocks
    int searchSteps = 0;             ///< Min/MaxGirth: planes along at -> to
    std::vector<PointSpec> via;      ///< SurfaceLength: landmarks the path passes between at and to
    double allowableError = 0.004;   ///< m: ISO 20685-1 maximum allowable error for its class
};

/// \brief The thesis's 28 Table 1 measurements on the right side, with landmarks of the built-in
/// body standing in where it has no anatomical equivalent (see docs/anthropometry.md).
const std::vector<Definition>& table1Definitions();

/// \brief Surface lengths (Kind::SurfaceLength) a tape laid on the skin takes through landmarks of the
/// built-in body (ISO 8559-1 style: arm length over the elbow, bust point to bust point, ...).
/// Not in Table 1 (whose items are all straight or planar); measure.standard takes them by id.
const std::vector<Definition>& surfaceLengthDefinitions();

struct Result {
    std::string id;
    double value = 0;          ///< m; NaN when missing
    std::string missingReason; ///< "" when measured
    std::vector<std::string> landmarksUsed;
    std::vector<Point> geometry; ///< the hull, or the two ends, for display
    double bridgedGap = 0;       ///< m: a girth's longest unsupported hull edge (QC)
    /// m: the section loop's or surface path's length over hole filling (remesh's `measured`
    /// scalar < 0.5) plus a path's straight jumps across holes; > 0 sets the QC flag "bridged".
    double bridgedLength = 0;
    double refitShift = 0; ///< m: HoleModel::Ellipse: the largest move of a filled point (Section::refitShift)
};

/// A section plane turned by hand, in degrees: `front` lowers the tape's front below its back
/// (about the transverse axis), `side` its left side below its right (about the AP axis).
struct PlaneTilt {
    static constexpr double kMaxDegrees = 45; ///< either way: beyond it a tape is no girth of that part
    double front = 0, side = 0;               ///< degrees
};

/// \brief Whether measurements of this kind take a section plane (girths and section breadths),
/// which a PlaneTilt can turn.
inline bool hasSectionPlane(Kind kind) {
    return kind == Kind::Girth || kind == Kind::MinGirth || kind == Kind::MaxGirth || kind == Kind::SectionBreadth;
}

/// Body frame: transverse (subject's left), antero-posterior (front), up.
struct BodyFrame {
    Point transverse{1, 0, 0}, ap{0, 1, 0}, up{0, 0, 1};
};
/// \brief The frame from the acromia when both are given (their line projected on the floor), else
/// x/y (also when the acromia lie within 5 cm of each other in plan).
/// \param landmarks by name, metres; "acromion_l" and "acromion_r" are used
BodyFrame bodyFrame(const std::map<std::string, Point>& landmarks);

/// \brief Measures one definition. A missing landmark, a plane that misses the body or an empty
/// section gives NaN with the reason; nothing throws for bad data.
/// `geodesic` chooses how SurfaceLength paths are found; `holes` how a single-part section
/// (limbs, head, neck; not the trunk's) crosses hole filling.
/// \param definition the measurement (table1Definitions or surfaceLengthDefinitions)
/// \param mesh       the body, metres, z up, floor at z = 0
/// \param landmarks  by name, metres
/// \param frame      the body's axes (bodyFrame)
/// \param geodesic   how SurfaceLength paths are found
/// \param holes      how single-part sections cross hole filling
/// \param tilt       a section plane turned by hand (an operator correcting it); none by default
/// \return the value (m) or NaN with the reason
Result measure(const Definition& definition, const io::Mesh& mesh, const std::map<std::string, Point>& landmarks,
               const BodyFrame& frame, const GeodesicOptions& geodesic = {}, HoleModel holes = HoleModel::Ellipse,
               const PlaneTilt& tilt = {});

} // namespace soma::measure
