// Geodesic surface lengths against closed forms: great-circle arcs on a sphere, helices on a
// cylinder (a straight line once unrolled), the thesis's jumps across a hole, and the QC length
// of sections and paths over hole filling.
#include "hw/phantoms.h"
#include "geometry/constants.h"
#include "hw/subjects/body.h"
#include "nodes/measure/geodesic_length.h"
#include "nodes/measure/standard_measures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace soma;
using measure::GeodesicMethod;
using measure::Point;

namespace {

using soma::geometry::kPi;

/// An open prism of `segments` sides (radius r to its vertices) and `rows` rows, z in [0, height];
/// faces whose centre lies in the (angle, z) window `hole` are left out.
struct Window {
    double angleFrom = 0, angleTo = 0, zFrom = 0, zTo = 0;
};
io::Mesh openPrism(double r, double height, int segments, int rows, const Window& hole = {}) {
    io::Mesh m;
    for (int k = 0; k <= rows; ++k)
        for (int i = 0; i < segments; ++i) {
            double a = 2 * kPi * i / segments;
            m.positions.push_back({float(r * std::cos(a)), float(r * std::sin(a)), float(height * k / rows)});
        }
    auto id = [&](int i, int k) { return static_cast<std::uint32_t>(k * segments + (i % segments)); };
    for (int k = 0; k < rows; ++k)
        for (int i = 0; i < segments; ++i) {
            double a = 2 * kPi * (i + 0.5) / segments, z = height * (k + 0.5) / rows;
            double signedA = a > kPi ? a - 2 * kPi : a;
            if (signedA > hole.angleFrom && signedA < hole.angleTo && z > hole.zFrom && z < hole.zTo) continue;
            m.triangles.push_back({id(i, k), id(i + 1, k), id(i + 1, k + 1)});
            m.triangles.push_back({id(i, k), id(i + 1, k + 1), id(i, k + 1)});
        }
    return m;
}

Point onCylinder(double r, double angle, double z) { return {r * std::cos(angle), r * std::sin(angle), z}; }

/// Length along the prism's polygon between two vertex angles (the unrolled abscissa), m.
double polygonArc(double r, int segments, double angle) {
    return angle / (2 * kPi / segments) * 2 * r * std::sin(kPi / segments);
}

measure::GeodesicOptions with(GeodesicMethod m) {
    measure::GeodesicOptions o;
    o.method = m;
    return o;
}

/// `measured` linear in the angle from `centre`: 0.5 exactly at +-halfWidth, 0 inside, 1 outside
/// beyond a ramp of `ramp` radians (wide enough that every triangle edge crossing 0.5 is on it).
void markFilledBand(io::Mesh& m, double centre, double halfWidth, double ramp) {
    std::vector<float>& measured = m.scalars["measured"];
    measured.clear();
    for (const io::Vec3f& p : m.positions) {
        double a = std::atan2(p[1], p[0]) - centre;
        a = std::abs(std::remainder(a, 2 * kPi));
        measured.push_back(float(std::clamp(0.5 + (a - halfWidth) / ramp, 0.0, 1.0)));
    }
}

} // namespace

// Great circle: R x the angle between the two points. The icosphere (1280 faces) is inscribed, so
// its geodesics run short (0.25% here); the methods differ from the exact one by their own error.
TEST(GeodesicLength, GreatCircleArcOnASphere) {
    const double R = 0.2, angle = 100 * kPi / 180;
    io::Mesh sphere = hw::sphere(R, 3);
    Point a{R, 0, 0}, b{R * std::cos(angle), R * std::sin(angle) * std::cos(0.3), R * std::sin(angle) * std::sin(0.3)};
    double truth = R * angle;
    measure::SurfacePath exact = measure::geodesicPath(sphere, {a, b}, with(GeodesicMethod::Exact));
    measure::SurfacePath heat = measure::geodesicPath(sphere, {a, b}, with(GeodesicMethod::Heat));
    measure::SurfacePath map = measure::geodesicPath(sphere, {a, b}, with(GeodesicMethod::DistanceMap));
    ASSERT_EQ(exact.error, "");
    ASSERT_EQ(heat.error, "");
    ASSERT_EQ(map.error, "");
    std::printf("great circle %.2f mm: exact %+.3f%%, heat %+.3f%%, distance map %+.3f%%\n", truth * 1e3,
                (exact.length / truth - 1) * 100, (heat.length / truth - 1) * 100, (map.length / truth - 1) * 100);
    EXPECT_NEAR(exact.length / truth, 1, 0.005); // measured -0.25%
    EXPECT_NEAR(map.length / truth, 1, 0.005);   // +0.06%
    EXPECT_NEAR(heat.length / truth, 1, 0.02);   // -1.2%
    EXPECT_NEAR(map.length / exact.length, 1, 0.005);
    EXPECT_EQ(exact.bridgedLength, 0);
    // The path is geometry on the sphere: its ends are the landmarks, its points near radius R.
    for (const Point& p : exact.points) EXPECT_NEAR(std::hypot(p[0], p[1], p[2]), R, 0.01 * R);
    EXPECT_NEAR(measure::bridgedLengthOf(exact.points, std::vector<double>(exact.points.size(), 1), {}), 0, 1e-12);
}

// A helix between two points of a cylinder unrolls to a straight line: sqrt(du^2 + dz^2), du the
// prism's polygon arc (0.13% shorter than r x angle at 36 sides).
TEST(GeodesicLength, HelixOnACylinderIsTheUnrolledStraightLine) {
    const double r = 0.1, turn = 120 * kPi / 180, rise = 0.1;
    const int sides = 36; // 10 degree sides: the turn ends on vertex angles
    io::Mesh prism = openPrism(r, 0.3, sides, 17);
    Point a = onCylinder(r, 0, 0.1), b = onCylinder(r, turn, 0.1 + rise);
    double truth = std::hypot(polygonArc(r, sides, turn), rise);
    EXPECT_NEAR(truth / std::hypot(r * turn, rise), 1, 0.0015);
    measure::SurfacePath exact = measure::geodesicPath(prism, {a, b}, with(GeodesicMethod::Exact));
    measure::SurfacePath heat = measure::geodesicPath(prism, {a, b}, with(GeodesicMethod::Heat));
    measure::SurfacePath map = measure::geodesicPath(prism, {a, b}, with(GeodesicMethod::DistanceMap));
    ASSERT_EQ(exact.error + heat.error + map.error, "");
    std::printf("helix %.2f mm: exact %+.4f%%, heat %+.3f%%, distance map %+.3f%%\n", truth * 1e3,
                (exact.length / truth - 1) * 100, (heat.length / truth - 1) * 100, (map.length / truth - 1) * 100);
    EXPECT_NEAR(exact.length / truth, 1, 1e-4);
    EXPECT_NEAR(map.length / truth, 1, 0.005);
    EXPECT_NEAR(heat.length / truth, 1, 0.03);
}

// The thesis's distance map on a holed prism: the front reaches the hole's border at -alpha and
// jumps straight to +alpha, so the path is the intact arc less the arc over the hole plus its
// chord. On a convex surface the chord is shorter: intact - jumping = 2 r (alpha - sin alpha) on
// the cylinder (less on the prism), the bound this asserts; without jumps it goes round the hole.
TEST(GeodesicLength, DistanceMapJumpsStraightAcrossAHole) {
    const double r = 0.1, z = 0.2, reach = 60 * kPi / 180, alpha = 15 * kPi / 180, holeHalfHeight = 0.04;
    const int sides = 48; // 7.5 degree sides: +-60 and +-15 degrees are vertex angles
    // 30 rows of 13.3 mm: z = 0.2 and the hole's top and bottom (0.16, 0.24) lie on rows.
    io::Mesh intact = openPrism(r, 0.4, sides, 30);
    io::Mesh holed = openPrism(r, 0.4, sides, 30, {-alpha, alpha, z - holeHalfHeight, z + holeHalfHeight});
    Point a = onCylinder(r, -reach, z), b = onCylinder(r, reach, z);
    double intactTruth = 2 * polygonArc(r, sides, reach);
    double chord = 2 * r * std::sin(alpha);
    double jumpTruth = 2 * (polygonArc(r, sides, reach) - polygonArc(r, sides, alpha)) + chord;

    measure::SurfacePath whole = measure::geodesicPath(intact, {a, b}, with(GeodesicMethod::DistanceMap));
    measure::SurfacePath jumping = measure::geodesicPath(holed, {a, b}, with(GeodesicMethod::DistanceMap));
    ASSERT_EQ(whole.error + jumping.error, "");
    EXPECT_NEAR(whole.length, intactTruth, 1e-6);
    EXPECT_NEAR(jumping.length, jumpTruth, 1e-6);
    EXPECT_LT(jumping.length, whole.length);
    EXPECT_LE(whole.length - jumping.length, 2 * r * (alpha - std::sin(alpha)));
    EXPECT_NEAR(jumping.length / whole.length, 1, 0.003); // 0.57 mm short on 209 mm
    EXPECT_NEAR(jumping.bridgedLength, chord, 1e-6);      // the jump is the QC's bridged length
    EXPECT_EQ(whole.bridgedLength, 0);

    // Without jumps the front goes round the hole: in the unrolled plane, two slanted lines to the
    // hole's corners and the top edge between them.
    measure::GeodesicOptions around = with(GeodesicMethod::DistanceMap);
    around.jumpHoles = false;
    measure::SurfacePath detour = measure::geodesicPath(holed, {a, b}, around);
    double u0 = polygonArc(r, sides, reach), ua = polygonArc(r, sides, alpha);
    double detourTruth = 2 * std::hypot(u0 - ua, holeHalfHeight) + 2 * ua;
    std::printf("hole: intact %.3f mm, jumping %.3f mm (truth %.3f), detour %.3f mm (truth %.3f, %+.3f%%)\n",
                whole.length * 1e3, jumping.length * 1e3, jumpTruth * 1e3, detour.length * 1e3, detourTruth * 1e3,
                (detour.length / detourTruth - 1) * 100);
    EXPECT_NEAR(detour.length / detourTruth, 1, 0.005);
}

// A girth's loop over a band of hole filling (measured < 0.5) reports that band's length: the
// prism polygon's share of the band's angle, 2 w r sin(pi/n)/(pi/n); a fully measured mesh 0.
TEST(GeodesicLength, GirthOverHoleFillingReportsTheBridgedArc) {
    const double r = 0.12, halfWidth = 0.4;
    const int sides = 128;
    io::Mesh cyl = hw::cylinder(r, 0.5, sides);
    markFilledBand(cyl, 1.0, halfWidth, 4 * 2 * kPi / sides);
    auto s = measure::sectionThrough(cyl, {{0, 0, 0.013}, {0, 0, 1}}, {});
    ASSERT_TRUE(s);
    double truth = 2 * halfWidth * r * std::sin(kPi / sides) / (kPi / sides);
    EXPECT_NEAR(s->filledLength, truth, 1e-5);
    EXPECT_NEAR(s->girth / (2 * kPi * r), 1, 0.005);

    measure::Definition waist;
    waist.id = "waist", waist.kind = measure::Kind::Girth, waist.at = {"navel"};
    std::map<std::string, Point> lm{{"navel", {r, 0, 0.013}}};
    measure::Result filled = measure::measure(waist, cyl, lm, {});
    EXPECT_NEAR(filled.bridgedLength, truth, 1e-5);
    markFilledBand(cyl, 1.0, -1, 1e-3); // every vertex measured
    EXPECT_EQ(measure::measure(waist, cyl, lm, {}).bridgedLength, 0);
}

// A surface path over the same kind of band: the straight unrolled helix crosses it over the
// band's share of its angle, so the bridged length is that share of the path's length.
TEST(GeodesicLength, SurfacePathOverHoleFillingReportsItsBridgedPart) {
    const double r = 0.1, turn = 120 * kPi / 180, rise = 0.1, halfWidth = 0.3;
    const int sides = 36;
    io::Mesh prism = openPrism(r, 0.3, sides, 17);
    markFilledBand(prism, turn / 2, halfWidth, 3 * 2 * kPi / sides);
    measure::SurfacePath exact = measure::geodesicPath(prism, {onCylinder(r, 0, 0.1), onCylinder(r, turn, 0.1 + rise)},
                                                       with(GeodesicMethod::Exact));
    ASSERT_EQ(exact.error, "");
    double share = 2 * halfWidth / turn;
    EXPECT_NEAR(exact.bridgedLength / (share * exact.length), 1, 0.002);
}

TEST(GeodesicLength, PathsThroughViaLandmarksAddTheirLegs) {
    const double R = 0.2;
    io::Mesh sphere = hw::sphere(R, 3);
    Point a{R, 0, 0}, b{0, R, 0}, c{0, 0, R};
    measure::SurfacePath abc = measure::geodesicPath(sphere, {a, b, c}, with(GeodesicMethod::Exact));
    measure::SurfacePath ab = measure::geodesicPath(sphere, {a, b}, with(GeodesicMethod::Exact));
    measure::SurfacePath bc = measure::geodesicPath(sphere, {b, c}, with(GeodesicMethod::Exact));
    ASSERT_EQ(abc.error + ab.error + bc.error, "");
    EXPECT_NEAR(abc.length, ab.length + bc.length, 1e-9);
    EXPECT_NEAR(abc.length / (R * kPi), 1, 0.01); // two quarter great circles
}

TEST(GeodesicLength, BadInputIsReportedNotThrown) {
    io::Mesh sphere = hw::sphere(0.2, 2);
    const io::Vec3f& v = sphere.positions[0]; // a vertex, on the sphere: 3 v is 2 R off the surface
    Point onSurface{v[0], v[1], v[2]}, far{3 * v[0], 3 * v[1], 3 * v[2]};
    measure::SurfacePath off = measure::geodesicPath(sphere, {onSurface, far}, {}, {"navel", "crotch"});
    EXPECT_EQ(off.error, "landmark 'crotch' is 400 mm from the surface (at most 100 mm)");
    EXPECT_NE(measure::geodesicPath(sphere, {{0.2, 0, 0}}).error, "");
    io::Mesh broken = sphere;
    broken.triangles[5][1] = 100000;
    EXPECT_EQ(measure::geodesicPath(broken, {{0.2, 0, 0}, {0, 0.2, 0}}).error, "triangle 5 names vertex 100000 of 162");
    // Two separate spheres: the second landmark cannot be reached.
    io::Mesh two = sphere;
    for (const io::Vec3f& p : sphere.positions) two.positions.push_back({p[0] + 1.0f, p[1], p[2]});
    for (io::Triangle t : sphere.triangles) two.triangles.push_back({t[0] + 162, t[1] + 162, t[2] + 162});
    std::string unreachable =
        measure::geodesicPath(two, {{0.2, 0, 0}, {1.2, 0, 0}}, with(GeodesicMethod::DistanceMap)).error;
    EXPECT_EQ(unreachable, "path point 2 cannot be reached on the surface from path point 1");
    // Only zero-area triangles: no surface point to put a landmark on.
    io::Mesh flat;
    flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    flat.triangles = {{0, 1, 2}};
    EXPECT_EQ(measure::geodesicPath(flat, {{0, 0, 0}, {1, 0, 0}}).error, "the mesh has no triangle of non-zero area");
    EXPECT_THROW(measure::geodesicMethodFromName("fast"), std::invalid_argument);
}

// The surface-length definitions on the built-in body's truth mesh: each path through its
// landmarks is at least the sum of the straight distances between them (a geodesic is never
// shorter than the chord), the two methods agree within their errors (0.2% long, 1-2% short), and
// on a closed, fully measured mesh nothing is bridged.
TEST(StandardMeasures, SurfaceLengthsOnTheVirtualSubject) {
    hw::Subject s = hw::makeBodySubject(hw::bodyPreset("female-average"), hw::posePreset("standard"), {0.012, 3});
    std::map<std::string, Point> lm;
    for (const hw::Landmark& l : s.landmarks) lm[l.name] = {l.position[0], l.position[1], l.position[2]};
    measure::BodyFrame frame = measure::bodyFrame(lm);
    for (const measure::Definition& d : measure::surfaceLengthDefinitions()) {
        measure::Result r = measure::measure(d, s.mesh, lm, frame);
        ASSERT_EQ(r.missingReason, "") << d.id;
        double chords = 0;
        for (std::size_t i = 0; i + 1 < r.landmarksUsed.size(); ++i)
            chords += measure::distanceBetween(lm[r.landmarksUsed[i]], lm[r.landmarksUsed[i + 1]]);
        std::printf("%-34s %7.1f mm (straight %7.1f mm)\n", d.id.c_str(), r.value * 1e3, chords * 1e3);
        EXPECT_GE(r.value, chords) << d.id;
        EXPECT_EQ(r.bridgedLength, 0) << d.id;
        EXPECT_LT(measure::distanceBetween(r.geometry.front(), lm[r.landmarksUsed.front()]), 0.005) << d.id;
        EXPECT_LT(measure::distanceBetween(r.geometry.back(), lm[r.landmarksUsed.back()]), 0.005) << d.id;
    }
    const measure::Definition& arm = measure::surfaceLengthDefinitions().front();
    measure::GeodesicOptions heat;
    heat.method = GeodesicMethod::Heat;
    double byHeat = measure::measure(arm, s.mesh, lm, frame, heat).value,
           byMap = measure::measure(arm, s.mesh, lm, frame).value;
    EXPECT_NEAR(byHeat / byMap, 1, 0.03);
    // A landmark missing from the set is named, as for every other kind.
    lm.erase("elbow_r");
    EXPECT_EQ(measure::measure(arm, s.mesh, lm, frame).missingReason, "landmark 'elbow_r' not provided");
}
