// Measurement kinds against closed forms on analytic phantoms; Table 1 on the virtual subject.
#include "hw/humanoid_phantom.h"
#include "hw/phantoms.h"
#include "hw/subjects/body.h"
#include "io/mesh_scalars.h"
#include "nodes/measure/standard_measures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace soma;
using measure::Point;

namespace {

io::Mesh shifted(io::Mesh m, float dx, std::int32_t label) {
    for (auto& p : m.positions) p[0] += dx;
    m.labels.assign(m.vertexCount(), label);
    return m;
}

io::Mesh joined(const io::Mesh& a, const io::Mesh& b) {
    io::Mesh m = a;
    auto offset = static_cast<std::uint32_t>(m.vertexCount());
    m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
    m.labels.insert(m.labels.end(), b.labels.begin(), b.labels.end());
    for (io::Triangle t : b.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    return m;
}

} // namespace

TEST(MeasureKinds, HeightDistanceAndBreadthAreExact) {
    EXPECT_DOUBLE_EQ(measure::heightAboveFloor({0.1, 0.2, 1.234}), 1.234);
    EXPECT_NEAR(measure::distanceBetween({0, 0, 0}, {0.3, 0.4, 0}), 0.5, 1e-15);
    EXPECT_NEAR(measure::projectedBreadth({-0.2, 0.05, 1.4}, {0.2, -0.03, 1.38}, {1, 0, 0}), 0.4, 1e-15);
    EXPECT_NEAR(measure::projectedBreadth({0, 0, 0}, {1, 1, 0}, {2, 2, 0}), std::sqrt(2.0), 1e-12);
}

TEST(MeasureKinds, CylinderGirthIsTwoPiR) {
    const double r = 0.15;
    io::Mesh cyl = hw::cylinder(r, 0.6, 256);
    auto s = measure::sectionThrough(cyl, {{0.05, 0, 0.1}, {0, 0, 1}}, {});
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->girth / (2 * M_PI * r), 1, 0.005);
    EXPECT_NEAR(measure::sectionExtent(*s, {1, 0, 0}), 2 * r, 1e-3);
}

TEST(MeasureKinds, TiltedPlaneOnCylinderIsAnEllipse) {
    const double r = 0.1, tilt = 30;
    io::Mesh cyl = hw::cylinder(r, 0.8, 256);
    Point n = measure::tiltedNormal({1, 0, 0}, tilt);
    auto s = measure::sectionThrough(cyl, {{0, 0, 0}, n}, {});
    ASSERT_TRUE(s);
    double truth = hw::ellipsePerimeter(r, r / std::cos(tilt * M_PI / 180));
    EXPECT_NEAR(s->girth / truth, 1, 0.005);
}

// soma serve's operator turns a girth's plane: the waist on a vertical cylinder tilted 20 degrees
// is the ellipse of semi-axes r and r / cos 20; a front tilt lowers the front (+AP), a side tilt
// the left (+transverse).
TEST(MeasureKinds, AnOperatorsTiltTurnsTheGirthPlaneAsTheClosedFormSays) {
    const double r = 0.1;
    io::Mesh cyl = shifted(hw::cylinder(r, 0.8, 256), 0, 2); // labelled trunk
    const measure::Definition* waist = nullptr;
    for (const measure::Definition& d : measure::table1Definitions())
        if (d.id == "waist_girth") waist = &d;
    ASSERT_TRUE(waist);
    const std::map<std::string, Point> lm = {{"navel", {0, r, 0}}};
    const double truth = hw::ellipsePerimeter(r, r / std::cos(20 * M_PI / 180));
    for (auto [tilt, axis] : {std::pair{measure::PlaneTilt{20, 0}, 1}, std::pair{measure::PlaneTilt{0, 20}, 0}}) {
        measure::Result res = measure::measure(*waist, cyl, lm, {}, {}, measure::HoleModel::Fill, tilt);
        EXPECT_NEAR(res.value / truth, 1, 0.005);
        auto lowest = std::min_element(res.geometry.begin(), res.geometry.end(),
                                       [](const Point& a, const Point& b) { return a[2] < b[2]; });
        EXPECT_GT((*lowest)[std::size_t(axis)], 0.9 * r) << "the tilted side is the lower one";
    }
    EXPECT_NEAR(measure::measure(*waist, cyl, lm, {}, {}, measure::HoleModel::Fill).value / (2 * M_PI * r), 1, 0.005);
}

TEST(MeasureKinds, EllipsoidEquatorMatchesRamanujan) {
    io::Mesh e = hw::ellipsoid(0.16, 0.11, 0.3, 6);
    auto s = measure::sectionThrough(e, {{0, 0, 0.0}, {0, 0, 1}}, {});
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->girth / hw::ellipsePerimeter(0.16, 0.11), 1, 0.005);
}

TEST(MeasureKinds, SectionKeepsOnlyTheRightPartAndTheNearestCluster) {
    const double r = 0.06;
    io::Mesh two = joined(shifted(hw::cylinder(r, 0.6, 128), -0.1f, 5), shifted(hw::cylinder(r, 0.6, 128), 0.1f, 6));
    double circle = 2 * M_PI * r;
    auto byLabel = measure::sectionThrough(two, {{-0.1, 0, 0}, {0, 0, 1}}, {6});
    ASSERT_TRUE(byLabel);
    EXPECT_NEAR(byLabel->girth / circle, 1, 0.005); // the nearest point lies on the other part: labels decide
    EXPECT_NEAR(byLabel->hull.front()[0], 0.1, r + 1e-3);
    auto nearest = measure::sectionThrough(two, {{-0.1, 0, 0}, {0, 0, 1}}, {});
    ASSERT_TRUE(nearest);
    EXPECT_NEAR(nearest->girth / circle, 1, 0.005);
    EXPECT_LT(nearest->hull.front()[0], 0);
    auto both = measure::sectionThrough(two, {{0, 0, 0}, {0, 0, 1}}, {}, true);
    ASSERT_TRUE(both);
    EXPECT_NEAR(both->girth / (circle + 4 * 0.1), 1, 0.005); // a stadium around both
    EXPECT_FALSE(measure::sectionThrough(two, {{0, 0, 2}, {0, 0, 1}}, {}));
}

TEST(EllipseFit, RecoversAnEllipseFromAThreeQuarterArc) {
    const double a = 0.05, b = 0.035, angle = 0.4;
    std::vector<measure::Point2> arc;
    for (int i = 0; i < 60; ++i) {
        double t = 1.5 * M_PI * i / 59; // 270 degrees
        double x = a * std::cos(t), y = b * std::sin(t);
        arc.push_back(
            {0.03 + x * std::cos(angle) - y * std::sin(angle), -0.02 + x * std::sin(angle) + y * std::cos(angle)});
    }
    std::optional<measure::Ellipse> e = measure::fitEllipse(arc);
    ASSERT_TRUE(e);
    EXPECT_NEAR(e->centre[0], 0.03, 1e-9);
    EXPECT_NEAR(e->centre[1], -0.02, 1e-9);
    EXPECT_NEAR(e->a, a, 1e-9);
    EXPECT_NEAR(e->b, b, 1e-9);
    EXPECT_NEAR(std::remainder(e->angle - angle, M_PI), 0, 1e-7); // an axis, either way along it
    measure::Point2 on = e->alongRay({0.03 + 0.01 * std::cos(angle), -0.02 + 0.01 * std::sin(angle)});
    EXPECT_NEAR(std::hypot(on[0] - 0.03, on[1] + 0.02), a, 1e-9);
}

TEST(EllipseFit, PointsOnALineOrTooFewFitNoEllipse) {
    std::vector<measure::Point2> line;
    for (int i = 0; i < 20; ++i) line.push_back({0.01 * i, 0.02 * i});
    EXPECT_FALSE(measure::fitEllipse(line));
    EXPECT_FALSE(measure::fitEllipse({{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0.5, 2}}));
}

namespace {

/// An open tube 10 cm tall over the closed contour `xy` (m, counter-clockwise), each vertex
/// labelled as its contour point.
io::Mesh prism(const std::vector<std::array<double, 2>>& xy, const std::vector<std::int32_t>& labels) {
    io::Mesh m;
    const auto n = static_cast<std::uint32_t>(xy.size());
    for (float z : {-0.05f, 0.05f})
        for (std::uint32_t i = 0; i < n; ++i)
            m.positions.push_back({float(xy[i][0]), float(xy[i][1]), z}), m.labels.push_back(labels[i]);
    for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t j = (i + 1) % n;
        m.triangles.push_back({i, j, n + j}), m.triangles.push_back({i, n + j, n + i});
    }
    return m;
}

/// The outline of a trunk (radius R at the origin) with an arm (radius r at (d, 0)) fused to it,
/// at about 1 mm spacing, and the arm's part of it: the arc outside the trunk, whose ends are
/// the creases at x = (d^2 - r^2 + R^2) / (2 d).
struct FusedArm {
    double R = 0.15, r = 0.05, d = 0.19;
    std::vector<std::array<double, 2>> outline;
    std::vector<double> alongArm; ///< per point: m along the outline from the nearer crease, < 0 on the trunk
    double creaseX() const { return (d * d - r * r + R * R) / (2 * d); }
    double creaseY() const { return std::sqrt(R * R - creaseX() * creaseX()); }
    double armAngle() const { return std::atan2(creaseY(), creaseX() - d); } ///< the crease seen from the arm's centre
    double girth() const { return 2 * r * armAngle() + 2 * creaseY(); }      ///< the arc outside plus the chord
    FusedArm() {
        const double trunkAngle = std::atan2(creaseY(), creaseX());
        for (int i = 0;; ++i) { // the trunk, from the upper crease round to the lower one
            const double a = trunkAngle + i * 0.001 / R;
            if (a > 2 * M_PI - trunkAngle) break;
            outline.push_back({R * std::cos(a), R * std::sin(a)});
            alongArm.push_back(-std::min(a - trunkAngle, 2 * M_PI - trunkAngle - a) * R);
        }
        for (int i = 0;; ++i) { // the arm, from the lower crease round to the upper one
            const double a = -armAngle() + i * 0.001 / r;
            if (a > armAngle()) break;
            outline.push_back({d + r * std::cos(a), r * std::sin(a)});
            alongArm.push_back(std::min(a + armAngle(), armAngle() - a) * r);
        }
    }
    /// Labels 4 (arm) from `offset` m along the outline beyond each crease (negative: onto the trunk).
    std::vector<std::int32_t> labels(double offset) const {
        std::vector<std::int32_t> out;
        for (double s : alongArm) out.push_back(s >= offset ? 4 : 2);
        return out;
    }
};

/// An elliptic cylinder (semi-axes 1.3 r along x and r along y) whose side beyond x = `flatAt` a
/// was not seen: flattened onto the plane x = flatAt a, as a remesh's fill, and marked unmeasured.
io::Mesh cylinderWithFlatFill(double r, double flatAt) {
    io::Mesh m = hw::cylinder(r, 0.6, 256);
    std::vector<float> measured(m.vertexCount(), 1.0f);
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        m.positions[i][0] *= 1.3f;
        if (m.positions[i][0] > flatAt * 1.3 * r)
            m.positions[i][0] = static_cast<float>(flatAt * 1.3 * r), measured[i] = 0;
    }
    m.scalars[io::kMeasuredScalar] = measured;
    return m;
}

} // namespace

// A segmentation draws the arm's boundary a few mm off the crease where the arm is fused to the
// trunk; the tape lies in the crease either way: the arc outside the trunk plus the chord across.
TEST(MeasureKinds, AFusedArmsGirthEndsAtTheCreaseWhereverItsLabelsEnd) {
    const FusedArm body;
    for (double offset : {0.0, 0.006, 0.012, -0.006, -0.012}) {
        io::Mesh m = prism(body.outline, body.labels(offset));
        auto s = measure::sectionThrough(m, {{body.d + body.r, 0, 0}, {0, 0, 1}}, {4});
        ASSERT_TRUE(s);
        EXPECT_NEAR(s->girth, body.girth(), 0.001) << "arm labels " << offset * 1e3 << " mm beyond the creases";
        EXPECT_NEAR(s->largestGap, 2 * body.creaseY(), 0.002);
    }
    // The scanner did not see into the crease: the arm's last 12 mm are fill, its labels end 8 mm
    // short. The crease beyond the arm's own fill is still found, the fill refitted onto the arm.
    io::Mesh unseen = prism(body.outline, body.labels(0.008));
    std::vector<float>& measured = unseen.scalars[io::kMeasuredScalar];
    for (int ring = 0; ring < 2; ++ring)
        for (double along : body.alongArm) measured.push_back(along >= 0 && along < 0.012 ? 0.0f : 1.0f);
    auto s = measure::sectionThrough(unseen, {{body.d + body.r, 0, 0}, {0, 0, 1}}, {4}, false, 0.02,
                                     measure::HoleModel::Ellipse);
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->girth, body.girth(), 0.001);
}

// Skin the segmentation gave the arm with no crease at either end (the chest's side beside a free
// arm) still belongs to the trunk's section; an arm fused by creases does not.
TEST(MeasureKinds, ATrunkSectionKeepsItsOwnSkinWhateverItsLabelsSay) {
    const double R = 0.15;
    std::vector<std::array<double, 2>> circle;
    std::vector<std::int32_t> labels;
    for (int i = 0; i < 942; ++i) {
        const double a = 2 * M_PI * i / 942;
        circle.push_back({R * std::cos(a), R * std::sin(a)});
        labels.push_back(std::abs(R * std::remainder(a, 2 * M_PI)) < 0.02 ? 4 : 2); // 4 cm labelled arm at +x
    }
    auto trunk = measure::sectionThrough(prism(circle, labels), {{-R, 0, 0}, {0, 0, 1}}, {2}, true);
    ASSERT_TRUE(trunk);
    EXPECT_NEAR(trunk->girth / (2 * M_PI * R), 1, 0.001);
    EXPECT_NEAR(measure::sectionExtent(*trunk, {1, 0, 0}), 2 * R, 1e-4);

    const FusedArm body;
    auto fused = measure::sectionThrough(prism(body.outline, body.labels(0.004)), {{-R, 0, 0}, {0, 0, 1}}, {2}, true);
    ASSERT_TRUE(fused);
    EXPECT_NEAR(measure::sectionExtent(*fused, {1, 0, 0}), R + body.creaseX(), 1e-3) << "the trunk ends at the creases";

    // Where the crease lies in a remesh's fill its shape is invented: the labels' end stands.
    io::Mesh webbed = prism(body.outline, body.labels(0.008));
    std::vector<float>& measured = webbed.scalars[io::kMeasuredScalar];
    for (int ring = 0; ring < 2; ++ring)
        for (double along : body.alongArm) measured.push_back(std::abs(along) < 0.015 ? 0.0f : 1.0f);
    auto inFill = measure::sectionThrough(webbed, {{-R, 0, 0}, {0, 0, 1}}, {2}, true);
    ASSERT_TRUE(inFill);
    const double labelsEnd = body.d + body.r * std::cos(body.armAngle() - 0.008 / body.r); // 8 mm onto the arm
    EXPECT_NEAR(measure::sectionExtent(*inFill, {1, 0, 0}), R + labelsEnd, 5e-4);
}

// Where an arm nearly touches the chest, a remesh caps the arm's own loop with fill whose labels
// are the trunk's (a web takes the labels of the parts it joins). That cap is no trunk skin: the
// trunk's section and its breadth end at the trunk's skin, 1 cm short of the cap.
TEST(MeasureKinds, ATrunkSectionLeavesTheTrunkLabelledFillOfAnotherLoop) {
    const double R = 0.15, r = 0.05, d = 0.21;
    std::vector<std::array<double, 2>> trunk, arm;
    std::vector<std::int32_t> trunkLabels, armLabels;
    std::vector<float> armMeasured;
    for (int i = 0; i < 942; ++i)
        trunk.push_back({R * std::cos(2 * M_PI * i / 942), R * std::sin(2 * M_PI * i / 942)}), trunkLabels.push_back(2);
    for (int i = 0; i < 314; ++i) {
        const double a = 2 * M_PI * i / 314;
        const bool cap = std::cos(a) < -0.7; // the quarter of the arm facing the trunk
        arm.push_back({d + r * std::cos(a), r * std::sin(a)});
        armLabels.push_back(cap ? 2 : 4), armMeasured.push_back(cap ? 0.0f : 1.0f);
    }
    io::Mesh m = joined(prism(trunk, trunkLabels), prism(arm, armLabels));
    std::vector<float> measured(2 * trunk.size(), 1.0f);
    for (int ring = 0; ring < 2; ++ring) measured.insert(measured.end(), armMeasured.begin(), armMeasured.end());
    m.scalars[io::kMeasuredScalar] = measured;
    auto s = measure::sectionThrough(m, {{-R, 0, 0}, {0, 0, 1}}, {2}, true);
    ASSERT_TRUE(s);
    EXPECT_NEAR(measure::sectionExtent(*s, {1, 0, 0}), 2 * R, 1e-4) << "not the arm's cap at x = d - r";
    EXPECT_NEAR(s->girth / (2 * M_PI * R), 1, 0.001);
}

TEST(MeasureKinds, EllipseHoleModelRestoresAGirthAcrossAFlatFill) {
    const double r = 0.045, truth = hw::ellipsePerimeter(1.3 * r, r);
    io::Mesh m = cylinderWithFlatFill(r, 0.7); // about 90 degrees of fill, as on an arm's medial face
    auto fill = measure::sectionThrough(m, {{0, 0, 0}, {0, 0, 1}}, {}, false, 0.02, measure::HoleModel::Fill);
    auto ellipse = measure::sectionThrough(m, {{0, 0, 0}, {0, 0, 1}}, {}, false, 0.02, measure::HoleModel::Ellipse);
    ASSERT_TRUE(fill && ellipse);
    EXPECT_LT(fill->girth / truth, 0.98); // the flat fill reads short
    EXPECT_NEAR(ellipse->girth / truth, 1, 0.003);
    EXPECT_NEAR(ellipse->refitShift, 1.3 * r * 0.3, 1e-3); // the fill's deepest point, on the long axis
    EXPECT_GT(ellipse->filledLength, 0);
}

// Across a narrow gap, a remesh's web to the trunk lies within its `measured` distance of the
// scan, so the arm's section carries skin off its oval: a stub 25 mm beyond the fill, 24 mm wide,
// which the first fit does not explain. The fit trimmed of that stub puts it on the oval with the
// fill; measure.standard 8 kept the fill (the fit not trusted), and the girth around the stub read
// long.
TEST(MeasureKinds, EllipseHoleModelPutsAWebFlaggedAsSkinOntoTheLimbsOval) {
    const double r = 0.045, truth = hw::ellipsePerimeter(1.3 * r, r);
    io::Mesh m = cylinderWithFlatFill(r, 0.7);
    std::vector<float>& measured = m.scalars[io::kMeasuredScalar];
    std::size_t stub = 0;
    for (std::size_t i = 0; i < m.vertexCount(); ++i)
        if (measured[i] == 0 && std::abs(m.positions[i][1]) < 0.012f) {
            m.positions[i][0] = float(1.3 * r + 0.025), measured[i] = 1, ++stub;
        }
    ASSERT_GT(stub, 0u);
    auto ellipse = measure::sectionThrough(m, {{0, 0, 0}, {0, 0, 1}}, {}, false, 0.02, measure::HoleModel::Ellipse);
    ASSERT_TRUE(ellipse);
    EXPECT_NEAR(ellipse->girth / truth, 1, 0.004);
    EXPECT_GT(ellipse->refitShift, 0.01); // the stub moved onto the oval
}

TEST(MeasureKinds, EllipseHoleModelKeepsAFillThatCoversMostOfTheLoop) {
    io::Mesh m = cylinderWithFlatFill(0.045, -0.6); // the skin seen on one side only
    auto fill = measure::sectionThrough(m, {{0, 0, 0}, {0, 0, 1}}, {}, false, 0.02, measure::HoleModel::Fill);
    auto ellipse = measure::sectionThrough(m, {{0, 0, 0}, {0, 0, 1}}, {}, false, 0.02, measure::HoleModel::Ellipse);
    ASSERT_TRUE(fill && ellipse);
    EXPECT_DOUBLE_EQ(ellipse->girth, fill->girth);
    EXPECT_EQ(ellipse->refitShift, 0);
}

TEST(StandardMeasures, MissingLandmarksAreReportedAndOthersStillMeasured) {
    io::Mesh cyl = hw::cylinder(0.1, 1.0, 128);
    for (auto& p : cyl.positions) p[2] += 0.5f;
    cyl.labels.assign(cyl.vertexCount(), 2);
    std::map<std::string, Point> lm = {{"navel", {0, 0.1, 0.9}}, {"acromion_l", {0.2, 0, 1.4}}};
    measure::BodyFrame f = measure::bodyFrame(lm);
    std::size_t measured = 0, missing = 0;
    for (const measure::Definition& d : measure::table1Definitions()) {
        measure::Result r = measure::measure(d, cyl, lm, f);
        if (std::isnan(r.value)) {
            ++missing;
            EXPECT_FALSE(r.missingReason.empty()) << d.id;
        } else {
            ++measured;
            EXPECT_EQ(d.id, "waist_girth");
            EXPECT_NEAR(r.value / (2 * M_PI * 0.1), 1, 0.005);
            EXPECT_EQ(r.landmarksUsed, std::vector<std::string>{"navel"});
        }
    }
    EXPECT_EQ(measured, 1u);
    EXPECT_EQ(missing, measure::table1Definitions().size() - 1);
    measure::Result r = measure::measure(measure::table1Definitions()[0], cyl, lm, f);
    EXPECT_EQ(r.missingReason, "landmark 'glabella' not provided");
    std::map<std::string, Point> off = {{"navel", {0, 0.1, 3.0}}}; // far above the body
    r = measure::measure(measure::table1Definitions()[6], cyl, off, f);
    EXPECT_TRUE(std::isnan(r.value));
    EXPECT_NE(r.missingReason.find("misses"), std::string::npos);
}

TEST(StandardMeasures, Table1OnTheVirtualSubjectMatchesItsTruth) {
    hw::Subject s = hw::makeBodySubject(hw::bodyPreset("female-average"), hw::posePreset("standard"), {0.006, 3});
    std::map<std::string, Point> lm;
    for (const hw::Landmark& l : s.landmarks) lm[l.name] = {l.position[0], l.position[1], l.position[2]};
    measure::BodyFrame f = measure::bodyFrame(lm);
    std::map<std::string, double> v;
    std::size_t measured = 0;
    for (const measure::Definition& d : measure::table1Definitions()) {
        measure::Result r = measure::measure(d, s.mesh, lm, f);
        v[d.id] = r.value;
        if (!std::isnan(r.value)) ++measured;
        std::printf("%-30s %9.1f mm  %s\n", d.id.c_str(), r.value * 1e3, r.missingReason.c_str());
    }
    EXPECT_EQ(measured, measure::table1Definitions().size()); // the built-in body has every landmark Table 1 uses
    // Same definitions as the body's own truth where they coincide.
    EXPECT_NEAR(v["waist_girth"], s.measurements.at("waist_girth"), 0.01);
    EXPECT_NEAR(v["biacromial_breadth"], s.measurements.at("biacromial_breadth"), 0.02);
    EXPECT_NEAR(v["hip_girth"], s.measurements.at("hip_girth"), 0.03);
    for (const char* id : {"arm_girth_relaxed", "forearm_girth", "wrist_girth", "calf_girth", "ankle_girth",
                           "mid_thigh_girth", "neck_girth"})
        EXPECT_TRUE(v[id] > 0.1 && v[id] < 0.7) << id << " " << v[id];
}

TEST(StandardMeasures, ChestGirthSpansTheWholeTrunkWhereTheArmsJoinIt) {
    // Arms hanging close: at the nipples (2 cm above the axillae on this body) the trunk's sides carry
    // arm labels, so the trunk section comes in a front and a back half. The tape spans both: the
    // body's calibrated chest girth (within its ~1% calibration), not one half (~17% short).
    hw::BodyParameters p = hw::bodyPreset("female-average");
    hw::Subject s = hw::makeBodySubject(p, hw::posePreset("arms-relaxed"), {0.008, 3});
    std::map<std::string, Point> lm;
    for (const hw::Landmark& l : s.landmarks) lm[l.name] = {l.position[0], l.position[1], l.position[2]};
    const auto& defs = measure::table1Definitions();
    auto chest =
        std::find_if(defs.begin(), defs.end(), [](const measure::Definition& d) { return d.id == "chest_girth"; });
    ASSERT_NE(chest, defs.end());
    measure::Result r = measure::measure(*chest, s.mesh, lm, measure::bodyFrame(lm));
    EXPECT_NEAR(r.value / p.chestGirth, 1, 0.015) << r.value;
}
