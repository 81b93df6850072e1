// The built-in parametric body: topology, stature and girths against the request, landmarks,
// labels, postures, ANSUR draws.
#include "hw/scanner/scanner.h"
#include "hw/subjects/ansur.h"
#include "hw/subjects/body.h"
#include "tests/hw/hw_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace soma::hw;

namespace {

constexpr double kVoxel = 0.006; // m: coarse enough for the ASan build, fine enough for 1% girths

Subject body(const std::string& preset, const std::string& pose, double voxel = kVoxel) {
    return makeBodySubject(bodyPreset(preset), posePreset(pose), {voxel, 3});
}

double landmarkX(const Subject& s, const std::string& name) { return s.landmark(name)->position[0]; }

} // namespace

TEST(BuiltinBody, ClosedAndGenusZeroWhenArmsAndLegsAreFree) {
    for (const char* pose : {"standard", "arms-relaxed", "legs-apart"}) {
        Subject s = body("female-average", pose);
        ScanStatistics st = scanStatistics(s.mesh);
        EXPECT_EQ(st.boundaryEdges, 0u) << pose;
        EXPECT_EQ(st.nonManifoldEdges, 0u) << pose;
        EXPECT_EQ(test::componentCount(s.mesh), 1u) << pose;
        EXPECT_EQ(test::eulerCharacteristic(s.mesh), 2) << pose << ": genus 0";
    }
}

TEST(BuiltinBody, JoinedHandsCloseTheArmsIntoARing) {
    Subject s = body("male-average", "hands-joined");
    EXPECT_EQ(scanStatistics(s.mesh).boundaryEdges, 0u);
    // The ring adds a handle; forearms resting on the belly may add more.
    EXPECT_LE(test::eulerCharacteristic(s.mesh), 0) << "joined hands make the arms and trunk a ring";
    EXPECT_LT(std::abs(landmarkX(s, "wrist_l")), 0.12);
}

TEST(BuiltinBody, StatureAndGirthsMatchTheRequest) {
    // Tape-like girths: convex hull of the mesh section, arms left out (sectionGirth).
    for (const char* preset : {"female-average", "male-average", "female-obese", "male-athletic"}) {
        BodyParameters p = bodyPreset(preset);
        Subject s = body(preset, "standard", 0.005);
        const auto& m = s.measurements;
        double legDrop = 0.004; // the standard posture's feet apart lower the head by a few mm
        EXPECT_NEAR(s.stature, p.stature - legDrop, 0.006) << preset;
        EXPECT_NEAR(m.at("chest_girth") / p.chestGirth, 1.0, 0.01) << preset;
        EXPECT_NEAR(m.at("waist_girth") / p.waistGirth, 1.0, 0.01) << preset;
        EXPECT_NEAR(m.at("hip_girth") / p.hipGirth, 1.0, 0.01) << preset;
        EXPECT_NEAR(m.at("thigh_girth") / p.thighGirth, 1.0, 0.03) << preset;
        EXPECT_NEAR(m.at("calf_girth") / p.calfGirth, 1.0, 0.03) << preset;
        EXPECT_NEAR(m.at("neck_girth") / p.neckGirth, 1.0, 0.03) << preset;
        // Thighs blended into the pelvis fill the top of the gap: the crotch sits 1-3 cm low.
        EXPECT_NEAR(m.at("crotch_height"), p.crotchHeight - 0.015, 0.015) << preset;
        std::printf(
            "%-15s stature %+.1f mm, girth errors chest %+.2f%% waist %+.2f%% hip %+.2f%% thigh %+.2f%% calf %+.2f%% "
            "neck %+.2f%%, crotch %+.1f mm\n",
            preset, 1e3 * (s.stature - p.stature), 100 * (m.at("chest_girth") / p.chestGirth - 1),
            100 * (m.at("waist_girth") / p.waistGirth - 1), 100 * (m.at("hip_girth") / p.hipGirth - 1),
            100 * (m.at("thigh_girth") / p.thighGirth - 1), 100 * (m.at("calf_girth") / p.calfGirth - 1),
            100 * (m.at("neck_girth") / p.neckGirth - 1), 1e3 * (m.at("crotch_height") - p.crotchHeight));
    }
}

TEST(BuiltinBody, LandmarksLieOnTheSurface) {
    Subject s = body("female-average", "standard");
    const char* expected[] = {"vertex",     "cervicale", "navel",    "crotch",          "acromion_l",
                              "acromion_r", "axilla_l",  "axilla_r", "elbow_l",         "elbow_r",
                              "wrist_l",    "wrist_r",   "knee_l",   "knee_r",          "ankle_l",
                              "ankle_r",    "nipple_l",  "nipple_r", "trochanterion_l", "trochanterion_r"};
    for (const char* name : expected) EXPECT_NE(s.landmark(name), nullptr) << name;
    MeshDistance distance(s.mesh, 0.02);
    // On the implicit surface; the mesh cuts creases (crotch, axillae) by up to half a voxel.
    for (const Landmark& l : s.landmarks) EXPECT_LT(distance(l.position), 0.5 * kVoxel) << l.name;
    EXPECT_NEAR(s.landmark("vertex")->position[2], s.stature, 1e-3);
    EXPECT_LT(landmarkX(s, "acromion_l"), 0) << "the subject faces +y, so its left is -x";
}

TEST(BuiltinBody, LabelsCoverEveryPart) {
    Subject s = body("male-average", "standard");
    ASSERT_EQ(s.mesh.labels.size(), s.mesh.vertexCount());
    std::vector<double> share(kBodyPartCount, 0);
    for (std::int32_t l : s.mesh.labels) share.at(l) += 1.0 / s.mesh.vertexCount();
    EXPECT_EQ(share[0], 0) << "every vertex has a part";
    for (int part = 1; part < kBodyPartCount; ++part) EXPECT_GT(share[part], 0.04) << bodyPartName(BodyPart(part));
    EXPECT_NEAR(share[3], share[4], 0.01) << "left and right arms alike";
    // Parts sit where they belong; the body faces +y, so its left is -x.
    for (std::size_t i = 0; i < s.mesh.vertexCount(); ++i) {
        auto part = BodyPart(s.mesh.labels[i]);
        if (part == BodyPart::Head) ASSERT_GT(s.mesh.positions[i][2], 0.8 * s.stature);
        if (part == BodyPart::ArmLeft) ASSERT_LT(s.mesh.positions[i][0], -0.1);
        if (part == BodyPart::LegRight) ASSERT_GT(s.mesh.positions[i][0], -0.02);
    }
}

TEST(BuiltinBody, PosturesMoveTheLimbs) {
    Subject standard = body("female-average", "standard");
    Subject touching = body("female-average", "arms-touching");
    Subject apart = body("female-average", "legs-apart");
    Subject together = body("female-average", "legs-touching");
    // The subject's left is -x: widths are right minus left.
    EXPECT_GT(landmarkX(touching, "wrist_l"), landmarkX(standard, "wrist_l") + 0.03);
    EXPECT_GT(landmarkX(apart, "ankle_r") - landmarkX(apart, "ankle_l"),
              landmarkX(standard, "ankle_r") - landmarkX(standard, "ankle_l") + 0.1);
    EXPECT_LT(landmarkX(together, "knee_r") - landmarkX(together, "knee_l"),
              landmarkX(standard, "knee_r") - landmarkX(standard, "knee_l"));
    // Touching arms join the trunk: each arm adds a handle.
    EXPECT_LT(test::eulerCharacteristic(touching.mesh), 2);
}

TEST(BuiltinBody, BadParametersAreRejected) {
    BodyParameters p = bodyPreset("female-average");
    p.stature = 3.0;
    EXPECT_THROW(BodyShape(p, posePreset("standard")), std::invalid_argument);
    EXPECT_THROW(bodyPreset("female-giant"), std::invalid_argument);
    EXPECT_THROW(posePreset("t-pose"), std::invalid_argument);
}

TEST(AnsurBodies, DrawsAreDeterministicAndFollowTheSurvey) {
    BodyParameters a = drawAnsurBody(Sex::Male, 11), b = drawAnsurBody(Sex::Male, 11), c = drawAnsurBody(Sex::Male, 12);
    EXPECT_EQ(a.stature, b.stature);
    EXPECT_EQ(a.waistGirth, b.waistGirth);
    EXPECT_NE(a.stature, c.stature);
    const AnsurStatistics& st = ansurStatistics(Sex::Female);
    double sum = 0, sumWaist = 0, sumChestWaist = 0, sumChest = 0, sumChest2 = 0, sumWaist2 = 0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
        BodyParameters p = drawAnsurBody(Sex::Female, 1000 + i);
        sum += p.stature, sumWaist += p.waistGirth, sumChest += p.chestGirth;
        sumChest2 += p.chestGirth * p.chestGirth, sumWaist2 += p.waistGirth * p.waistGirth,
            sumChestWaist += p.chestGirth * p.waistGirth;
    }
    EXPECT_NEAR(sum / n * 1000, st.mean[0], 4 * st.sd[0] / std::sqrt(n));
    double cov = sumChestWaist / n - sumChest / n * sumWaist / n;
    double r =
        cov / std::sqrt((sumChest2 / n - sumChest * sumChest / n / n) * (sumWaist2 / n - sumWaist * sumWaist / n / n));
    EXPECT_NEAR(r, st.correlation[1][2], 0.05) << "chest-waist correlation survives the draw";
    Subject s = makeBodySubject(drawAnsurBody(Sex::Female, 3), posePreset("arms-relaxed"), {0.008, 3});
    EXPECT_EQ(scanStatistics(s.mesh).boundaryEdges, 0u);
}
