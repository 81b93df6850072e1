// MakeHuman bodies from thin to obese (truth labels from the rig's skinning weights) and SMPL
// bodies: labels, trunk axis and the circumference profile against the true segmentation.
#include "tests/nodes/segment/support.h"
#include "geometry/constants.h"
#include "geometry/principal_axis.h"

#include "hw/subjects/mesh_subjects.h"
#include "nodes/measure/trunk_profile.h"
#include "nodes/segment/body_segmentation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>

using namespace soma;

namespace {

using soma::geometry::kPi;

struct Subject {
    const char* name;
    std::vector<std::pair<std::string, double>> targets;
    // Goals are 0.95 and 9 mm; where a subject misses them its measured figure is the bound,
    // so a regression still fails (docs/segmentation.md discusses the shortfalls).
    double trunkAgreement = 0.95;
    double circumferenceTolerance = 0.009; ///< m
};

const std::vector<Subject>& subjects() {
    static const std::vector<Subject> all = {
        {"base", {}},
        {"female-thin",
         {{"macrodetails/caucasian-female-young", 1},
          {"macrodetails/universal-female-young-averagemuscle-minweight", 1}}},
        {"female-obese",
         {{"macrodetails/caucasian-female-young", 1},
          {"macrodetails/universal-female-young-averagemuscle-maxweight", 1}}},
        {"male-obese",
         {{"macrodetails/caucasian-male-young", 1}, {"macrodetails/universal-male-young-minmuscle-maxweight", 1}}},
    };
    return all;
}

double degreesBetween(const segment::Vec3& a, const segment::Vec3& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / kPi;
}

/// Centroid line of the trunk-labelled part of horizontal sections between 4% of the stature
/// above the crotch and the axillae (what segment.body fits, on truth labels).
segment::Vec3 trueTrunkAxis(const io::Mesh& mesh, const segment::TrunkFrame& frame) {
    segment::MeshSlicer slicer(mesh, segment::Vec3::UnitZ(), segment::Vec3::UnitX(), segment::Vec3::UnitY());
    std::vector<segment::Vec3> centres;
    double z0 = frame.origin.z() + 0.04 * frame.stature, z1 = frame.origin.z() + frame.axilla;
    for (double z = z0; z < z1; z += 0.005) {
        std::vector<segment::Vec2> pts;
        for (const auto& loop : slicer.section(z)) {
            std::vector<segment::Vec2> own;
            for (std::size_t i = 0; i < loop.points.size(); ++i)
                if (loop.labels[i] == segment::kTrunk) own.push_back(loop.points[i]);
            if (own.size() >= 3 && segment::polygonArea(own) > segment::polygonArea(pts)) pts = own;
        }
        if (pts.size() >= 3) {
            segment::Vec2 c = segment::polygonCentroid(pts);
            centres.emplace_back(c.x(), c.y(), z);
        }
    }
    const segment::Vec3 axis = geometry::principalAxis(centres);
    return axis.z() < 0 ? segment::Vec3(-axis) : axis;
}

class MakeHumanSubject : public ::testing::TestWithParam<Subject> {};

} // namespace

TEST_P(MakeHumanSubject, LabelsAxisAndCircumferenceAgreeWithTheRig) {
    auto subject = test::makeHuman(GetParam().targets);
    if (!subject) GTEST_SKIP() << "../shared/data/makehuman not found";
    const io::Mesh& mesh = subject->mesh;
    segment::BodySegmentation body = segment::segmentBody(mesh);
    std::vector<double> agree = segment::labelAgreement(mesh.labels, body.labels);
    std::printf("  %s: trunk %.3f arm L %.3f R %.3f leg L %.3f R %.3f head %.3f reliable %d\n", GetParam().name,
                agree[segment::kTrunk], agree[segment::kArmLeft], agree[segment::kArmRight], agree[segment::kLegLeft],
                agree[segment::kLegRight], agree[segment::kHead], int(body.reliable));
    for (const auto& issue : body.issues) std::printf("    issue: %s\n", issue.c_str());
    if (std::getenv("SOMA_SEGMENT_DEBUG")) { // where the truth's trunk went
        std::map<std::pair<int, int>, int> misses;
        for (std::size_t i = 0; i < mesh.positions.size(); ++i)
            if (mesh.labels[i] == segment::kTrunk && body.labels[i] != segment::kTrunk)
                ++misses[{body.labels[i], int(mesh.positions[i][2] / body.frame.stature * 20)}];
        for (auto& [key, n] : misses)
            std::printf("    trunk->%s at %d%%: %d\n", io::bodyPartName(key.first), key.second * 5, n);
    }
    EXPECT_GE(agree[segment::kTrunk], GetParam().trunkAgreement);
    for (int p = segment::kArmLeft; p <= segment::kLegRight; ++p) EXPECT_GE(agree[p], 0.90) << io::bodyPartName(p);

    // Trunk axis: the same definition (centroid line of the trunk's horizontal sections) on the
    // rig's own trunk labels; the rig's spine line (hip joints to neck joint) for reference.
    segment::Vec3 truthAxis = trueTrunkAxis(mesh, body.frame);
    double axisError = degreesBetween(body.frame.axis, truthAxis);
    segment::Vec3 spine = segment::toVec3(subject->neckJoint) - segment::toVec3(subject->hipJoints);
    std::printf("    trunk axis %.2f deg from the true-segmentation axis, %.2f deg from the rig's spine line\n",
                axisError, degreesBetween(body.frame.axis, spine));
    EXPECT_LT(axisError, 3.0);

    // Circumference profile in the same frame: our labels against the rig's.
    io::Mesh ours = mesh, truth = mesh;
    ours.labels = body.labels;
    measure::TrunkProfile a = measure::trunkProfile(ours, body.frame, 0.005),
                          b = measure::trunkProfile(truth, body.frame, 0.005);
    // From the hip level (or 15% of crotch..axilla, whichever is higher) up: below it the rig
    // weights the sides of the hips to the thighs along an oblique line that no section plane
    // follows (a definitional, not a segmentation, difference: up to 100 mm there).
    double from = std::max(0.15 * a.axilla, measure::trunkDescriptors(a, body.frame.shoulder).hipLevel);
    double worst = 0, worstAt = 0;
    std::size_t compared = 0;
    for (const auto& sa : a.slices)
        for (const auto& sb : b.slices)
            if (std::abs(sa.s - sb.s) < 1e-9 && sa.s >= from && sa.s <= 0.95 * a.axilla) {
                ++compared;
                if (std::abs(sa.circumference - sb.circumference) > worst)
                    worst = std::abs(sa.circumference - sb.circumference), worstAt = sa.s;
            }
    std::printf("    circumference profile: %zu slices from the hip level (%.0f mm), worst difference %.1f mm at %.0f "
                "mm above the crotch\n",
                compared, 1000 * from, 1000 * worst, 1000 * worstAt);
    if (std::getenv("SOMA_SEGMENT_DEBUG")) { // label pairs around the worst slice
        std::map<std::pair<int, int>, int> pairs;
        double z = body.frame.origin.z() + worstAt;
        for (std::size_t i = 0; i < mesh.positions.size(); ++i)
            if (std::abs(mesh.positions[i][2] - z) < 0.01 && mesh.labels[i] != body.labels[i])
                ++pairs[{mesh.labels[i], body.labels[i]}];
        for (auto& [k, n] : pairs)
            std::printf("    near worst: truth %s ours %s: %d\n", io::bodyPartName(k.first), io::bodyPartName(k.second),
                        n);
    }
    EXPECT_GT(compared, 40u);
    EXPECT_LT(worst, GetParam().circumferenceTolerance);
}

INSTANTIATE_TEST_SUITE_P(Bodies, MakeHumanSubject, ::testing::ValuesIn(subjects()), [](const auto& info) {
    std::string name = info.param.name;
    for (char& c : name)
        if (c == '-') c = '_';
    return name;
});

// T-pose arms run level with the shoulders, where a section cannot part arm from trunk; below
// them the armpit's web widens the sections into the arms. segment.body 41 takes the lateral
// limits below that web (before, the limits took the web in: half width 0.29-0.36 m, flagged
// unreliable, and the woman's right arm was not found). Truth: hw::smplSubject's labels (arms
// beyond 0.105 of the stature from the midline above 0.65 of it).
TEST(SmplBody, TPoseArmsArePartedBelowTheArmpitWeb) {
    for (const char* name : {"human_man", "human_woman"}) {
        std::string path = test::sharedData(std::string("smpl/") + name + ".obj");
        if (path.empty()) GTEST_SKIP() << "../shared/data/smpl not found";
        hw::Subject subject = hw::smplSubject(path);
        segment::BodySegmentation body = segment::segmentBody(subject.mesh);
        std::vector<double> agree = segment::labelAgreement(subject.mesh.labels, body.labels);
        double tilt = degreesBetween(body.frame.axis, segment::Vec3::UnitZ());
        std::printf("  %s: axis %.2f deg from vertical, reliable %d, half width %.0f mm; trunk %.3f arm L %.3f R %.3f "
                    "leg L %.3f R %.3f\n",
                    name, tilt, int(body.reliable), 1000 * body.frame.lateralHalfWidth, agree[2], agree[3], agree[4],
                    agree[5], agree[6]);
        for (const auto& issue : body.issues) std::printf("    issue: %s\n", issue.c_str());
        EXPECT_TRUE(body.reliable) << name;
        EXPECT_LT(tilt, 3.0) << name;
        EXPECT_NEAR(body.frame.lateralHalfWidth, 0.105 * body.frame.stature, 0.02) << name;
        EXPECT_GE(agree[segment::kTrunk], 0.90) << name;
        for (int p = segment::kArmLeft; p <= segment::kLegRight; ++p)
            EXPECT_GE(agree[p], 0.85) << name << " " << io::bodyPartName(p);
    }
}

namespace {

struct PosedSubject {
    const char* name;
    hw::MakeHumanBuild build;
    const char* pose;
};

class PosedMakeHuman : public ::testing::TestWithParam<PosedSubject> {};

} // namespace

// The issue's postures on MakeHuman builds, truth from the rig: trunk at least 95% and each limb
// at least 90% correct. Measured with segment.body 18 on 5 builds x 4 postures (rest, arms
// relaxed, arms touching, legs touching): trunk 0.975-1.000, arms 0.942-0.988, legs 0.957-0.994.
// These four were the hardest with segment.body 14: the thin female's hand rests on her thigh (it
// seeded the leg, which took the forearm: arms 0.164 with segment.body 13), the average female's
// touching thighs gave the lowest trunk, the obese male's the lowest arms and legs.
TEST_P(PosedMakeHuman, LabelsAgreeWithTheRigInTheIssuesPostures) {
    const std::string data = hw::findSharedData();
    if (data.empty()) GTEST_SKIP() << "../shared/data not found";
    const PosedSubject& s = GetParam();
    hw::Subject subject = hw::makeHumanSubject(data, s.build, s.pose);
    segment::BodySegmentation body = segment::segmentBody(subject.mesh);
    std::vector<double> agree = segment::labelAgreement(subject.mesh.labels, body.labels);
    std::printf("  %s %s: trunk %.3f arm L %.3f R %.3f leg L %.3f R %.3f\n", s.name, s.pose, agree[segment::kTrunk],
                agree[segment::kArmLeft], agree[segment::kArmRight], agree[segment::kLegLeft],
                agree[segment::kLegRight]);
    EXPECT_GE(agree[segment::kTrunk], 0.95);
    for (int p = segment::kArmLeft; p <= segment::kLegRight; ++p) EXPECT_GE(agree[p], 0.90) << io::bodyPartName(p);
}

INSTANTIATE_TEST_SUITE_P(Postures, PosedMakeHuman,
                         ::testing::Values(PosedSubject{"female_thin", {0, 0.5, 0}, "arms-touching"},
                                           PosedSubject{"female_average", {0, 0.5, 0.5}, "legs-touching"},
                                           PosedSubject{"male_obese", {1, 0, 1}, "legs-touching"},
                                           PosedSubject{"male_obese", {1, 0, 1}, "arms-relaxed"}),
                         [](const auto& info) {
    std::string name = std::string(info.param.name) + "_" + info.param.pose;
    for (char& c : name)
        if (c == '-') c = '_';
    return name;
});

namespace {

/// `mesh` with its upper body turned by `degrees` about the vertical through the trunk's centre:
/// the turn grows smoothly from none at `from` to all of it at `to` (m above the floor), and the
/// arms and head turn with the shoulders, the legs not at all.
io::Mesh twistedAboveTheLegs(io::Mesh mesh, double degrees, double from, double to) {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    int n = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        if (mesh.labels[i] == segment::kTrunk && std::abs(mesh.positions[i][2] - to) < 0.02)
            centre += Eigen::Vector2d(mesh.positions[i][0], mesh.positions[i][1]), ++n;
    centre /= n;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        auto& p = mesh.positions[i];
        const std::int32_t part = mesh.labels[i];
        const double t = part == segment::kLegLeft || part == segment::kLegRight ? 0
                         : part == segment::kTrunk ? std::clamp((p[2] - from) / (to - from), 0.0, 1.0)
                                                   : 1.0;
        const double a = degrees * kPi / 180 * t * t * (3 - 2 * t); // smoothstep: no crease at either end
        const Eigen::Vector2d d = Eigen::Vector2d(p[0], p[1]) - centre;
        p[0] = float(centre.x() + std::cos(a) * d.x() - std::sin(a) * d.y());
        p[1] = float(centre.y() + std::sin(a) * d.x() + std::cos(a) * d.y());
    }
    return mesh;
}

} // namespace

// A trunk twisted above its legs: SCAPE's standing poses turn the shoulder girdle 19-60 degrees
// from the line between the knees, and lateral planes across the knees' direction cut the
// shoulders obliquely (mesh026: one deltoid in the trunk, AP diameter 0.41 m against the
// reference pose's 0.29). segment.body 50 segments such a trunk again across its shoulders.
// Here MakeHuman's average man turned 25 degrees from the crotch (0.47 of the stature) to the
// axillae (0.72); truth: the rig's labels, carried by the turn. Measured on the shoulders (0.72-0.84
// of the stature, trunk and arm vertices): 0.941 right, against 0.944 untwisted and 0.883 across
// the knees (segment.body 49); every part 0.965 or more.
TEST(TwistedTrunk, IsSegmentedAcrossItsShoulders) {
    const std::string data = hw::findSharedData();
    if (data.empty()) GTEST_SKIP() << "../shared/data not found";
    hw::Subject subject = hw::makeHumanSubject(data, {1, 0.5, 0.5}, "standard");
    const io::Mesh twisted = twistedAboveTheLegs(subject.mesh, 25, 0.47 * subject.stature, 0.72 * subject.stature);
    const segment::BodySegmentation body = segment::segmentBody(twisted);
    const std::vector<double> agree = segment::labelAgreement(twisted.labels, body.labels);
    std::printf("  trunk %.3f arm L %.3f R %.3f leg L %.3f R %.3f; reliable %d\n", agree[segment::kTrunk],
                agree[segment::kArmLeft], agree[segment::kArmRight], agree[segment::kLegLeft],
                agree[segment::kLegRight], int(body.reliable));
    for (const auto& issue : body.issues) std::printf("    issue: %s\n", issue.c_str());
    // The shoulders, where the planes part arm from trunk: above the axillae, below the neck.
    int shoulder = 0, right = 0;
    for (std::size_t i = 0; i < twisted.positions.size(); ++i) {
        const double h = twisted.positions[i][2] / subject.stature;
        const std::int32_t part = twisted.labels[i];
        if (h < 0.72 || h > 0.84 ||
            (part != segment::kTrunk && part != segment::kArmLeft && part != segment::kArmRight))
            continue;
        ++shoulder, right += body.labels[i] == part;
    }
    std::printf("  shoulders: %.3f of %d vertices\n", double(right) / shoulder, shoulder);
    EXPECT_GE(double(right) / shoulder, 0.92);
    EXPECT_GE(agree[segment::kTrunk], 0.95);
    for (int p = segment::kArmLeft; p <= segment::kLegRight; ++p) EXPECT_GE(agree[p], 0.90) << io::bodyPartName(p);
    ASSERT_FALSE(body.issues.empty());
    EXPECT_NE(body.issues.back().find("the shoulders are turned"), std::string::npos) << body.issues.back();
    // Beyond 30 degrees the pelvis is read far off its own axes: flagged.
    const segment::BodySegmentation far =
        segment::segmentBody(twistedAboveTheLegs(subject.mesh, 40, 0.47 * subject.stature, 0.72 * subject.stature));
    EXPECT_FALSE(far.reliable);
    ASSERT_FALSE(far.issues.empty());
    EXPECT_NE(far.issues.back().find("not validated"), std::string::npos) << far.issues.back();
}
