// The built-in body's bony and extremity landmarks (glabella, dactylion, iliospinale, iliocristale,
// pternion, akropodion): on the surface, and where anatomy and the ANSUR II survey put them.
#include "hw/scanner/scanner.h"
#include "hw/subjects/ansur.h"
#include "hw/subjects/body.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace soma::hw;

namespace {

constexpr double kVoxel = 0.006; // m: coarse enough for the ASan build

// ANSUR II (2012) iliocristaleheight / stature, mean and SD over the survey (scripts/ansur_stats.py
// style: per-subject ratios of the public CSVs); Phantom (Ross & Wilson 1974) iliospinale height
// 94.11 (SD 4.71) of 170.18 cm stature, as ANSUR II has no iliospinale height.
struct Ratio {
    double mean, sd;
};
Ratio iliocristaleRatio(Sex sex) { return sex == Sex::Female ? Ratio{0.6113, 0.0129} : Ratio{0.6044, 0.0128}; }
constexpr Ratio kIliospinaleRatio{94.11 / 170.18, 4.71 / 170.18};
// ANSUR II footlength / stature: the body's foot is built from these (female 0.1513, male 0.1544).
double footRatio(Sex sex) { return sex == Sex::Female ? 0.151 : 0.154; }

const char* const kNewLandmarks[] = {"glabella",      "dactylion_l",    "dactylion_r",    "iliospinale_l",
                                     "iliospinale_r", "iliocristale_l", "iliocristale_r", "pternion_l",
                                     "pternion_r",    "akropodion_l",   "akropodion_r"};

openvdb::Vec3d at(const std::vector<Landmark>& lm, const std::string& name) {
    for (const Landmark& l : lm)
        if (l.name == name) return l.position;
    ADD_FAILURE() << "no landmark " << name;
    return openvdb::Vec3d(NAN);
}

bool has(const std::vector<Landmark>& lm, const std::string& name) {
    for (const Landmark& l : lm)
        if (l.name == name) return true;
    return false;
}

double stature(const std::vector<Landmark>& lm) { return at(lm, "vertex")[2]; }

} // namespace

TEST(BodyLandmarks, NewLandmarksLieOnTheImplicitSurfaceInEveryPose) {
    for (const std::string& pose : poseNames()) {
        BodyShape b(bodyPreset("female-obese"), posePreset(pose));
        std::vector<Landmark> lm = b.landmarks();
        for (const char* name : kNewLandmarks) {
            ASSERT_TRUE(has(lm, name)) << name << " in " << pose;
            EXPECT_LT(std::abs(b.distance(at(lm, name))), 1e-3) << name << " in " << pose; // m
        }
    }
}

TEST(BodyLandmarks, PelvicHeightsFollowTheSurveyRatiosInEveryPreset) {
    for (const std::string& preset : bodyPresetNames()) {
        BodyShape b(bodyPreset(preset), posePreset("standard"));
        std::vector<Landmark> lm = b.landmarks();
        double h = stature(lm);
        Ratio crest = iliocristaleRatio(b.parameters().sex);
        for (const char* sfx : {"_l", "_r"}) {
            openvdb::Vec3d spine = at(lm, std::string("iliospinale") + sfx),
                           crestPoint = at(lm, std::string("iliocristale") + sfx);
            EXPECT_NEAR(spine[2] / h, kIliospinaleRatio.mean, 4 * kIliospinaleRatio.sd) << preset << sfx;
            EXPECT_NEAR(crestPoint[2] / h, crest.mean, 4 * crest.sd) << preset << sfx;
            // The spine is on the front of the pelvis, the crest point on its side (mid-axillary line).
            EXPECT_GT(spine[1], crestPoint[1] + 0.03) << preset << sfx;
            EXPECT_LT(std::abs(crestPoint[1] - spine[1]), 0.2) << preset << sfx;
            EXPECT_GT(std::abs(crestPoint[0]), std::abs(spine[0])) << preset << sfx;
        }
        std::printf("%-15s iliospinale/stature %.4f, iliocristale/stature %.4f\n", preset.c_str(),
                    at(lm, "iliospinale_r")[2] / h, at(lm, "iliocristale_r")[2] / h);
        // Left is -x: the pair is mirror-symmetric about the mid-sagittal plane.
        EXPECT_NEAR(at(lm, "iliocristale_l")[0], -at(lm, "iliocristale_r")[0], 1e-4) << preset;
    }
}

TEST(BodyLandmarks, PelvicLandmarksAreTheFrontAndSideExtremesOfTheirSection) {
    // Independent of the construction: the skin's extreme in the section of the arm-free shape,
    // found by brute force over a grid of rays.
    BodyShape b(bodyPreset("male-average"), posePreset("standard"));
    std::vector<Landmark> lm = b.landmarks();
    openvdb::Vec3d crest = at(lm, "iliocristale_r");
    double widest = 0;
    for (double y = crest[1] - 0.08; y <= crest[1] + 0.08; y += 0.002)
        for (double x = 0.05; x < 0.4; x += 0.0005)
            if (b.part({x, y, crest[2]}) == BodyPart::Trunk && b.distance({x, y, crest[2]}) < 0)
                widest = std::max(widest, x);
    EXPECT_NEAR(crest[0], widest, 0.002) << "iliocristale is the side of the trunk at its level";
    openvdb::Vec3d spine = at(lm, "iliospinale_r");
    double front = -1;
    for (double y = 0; y < 0.4; y += 0.0005)
        if (b.distance({spine[0], y, spine[2]}) < 0) front = y;
    EXPECT_NEAR(spine[1], front, 0.001) << "iliospinale is on the front skin";
}

TEST(BodyLandmarks, DactylionIsTheHandPointFarthestFromTheWrist) {
    // Brute force on the implicit surface: rays parallel to the forearm on a 2 mm lattice 2.4 cm
    // around the fingertip; the arm's surface point farthest from the wrist along that axis.
    for (const char* pose : {"standard", "arms-relaxed", "arms-touching"}) {
        BodyShape b(bodyPreset("female-average"), posePreset(pose));
        std::vector<Landmark> lm = b.landmarks();
        for (const char* sfx : {"_l", "_r"}) {
            BodyPart arm = std::string(sfx) == "_l" ? BodyPart::ArmLeft : BodyPart::ArmRight;
            openvdb::Vec3d tip = at(lm, std::string("dactylion") + sfx), wrist = at(lm, std::string("wrist") + sfx);
            openvdb::Vec3d axis =
                (wrist - at(lm, std::string("elbow") + sfx)).unit(); // the hanging hand continues the forearm
            openvdb::Vec3d u = axis.cross(openvdb::Vec3d(0, 1, 0)).unit(), v = axis.cross(u);
            double farthest = -1e9;
            for (double a = -0.024; a <= 0.024; a += 0.002)
                for (double c = -0.024; c <= 0.024; c += 0.002) {
                    openvdb::Vec3d from = tip + u * a + v * c + axis * 0.02;
                    double t = 0;
                    while (t < 0.08 && b.distance(from - axis * t) >= 0) t += 0.001;
                    if (t >= 0.08) continue;
                    double lo = t - 0.001, hi = t; // outside at lo, inside at hi
                    for (int i = 0; i < 12; ++i)
                        (b.distance(from - axis * (0.5 * (lo + hi))) >= 0 ? lo : hi) = 0.5 * (lo + hi);
                    openvdb::Vec3d p = from - axis * hi;
                    if (b.part(p) == arm) farthest = std::max(farthest, (p - wrist).dot(axis));
                }
            EXPECT_NEAR((tip - wrist).dot(axis), farthest, 0.002) << pose << sfx;
            std::printf("%-13s %s dactylion - farthest hand point along the forearm: %+.2f mm\n", pose, sfx,
                        1e3 * ((tip - wrist).dot(axis) - farthest));
            // Midstylion-dactylion is about the ANSUR II hand length (0.111 of stature, SD 0.0047).
            EXPECT_NEAR((tip - wrist).length() / stature(lm), 0.111, 4 * 0.0047) << pose << sfx;
        }
    }
}

TEST(BodyLandmarks, DactylionFollowsTheJoinedHands) {
    BodyShape hanging(bodyPreset("male-average"), posePreset("standard"));
    BodyShape joined(bodyPreset("male-average"), posePreset("hands-joined"));
    std::vector<Landmark> a = hanging.landmarks(), b = joined.landmarks();
    // Hanging: the fingertips are the arm's lowest points, beside the thighs; joined: in front of
    // the belly, as far from the wrist as in the hanging hand (the hand is rigid).
    EXPECT_LT(at(a, "dactylion_r")[2], at(a, "wrist_r")[2] - 0.15);
    EXPECT_GT(at(b, "dactylion_r")[1], at(b, "navel")[1] + 0.05);
    EXPECT_NEAR((at(b, "dactylion_r") - at(b, "wrist_r")).length(), (at(a, "dactylion_r") - at(a, "wrist_r")).length(),
                0.02);
}

TEST(BodyLandmarks, GlabellaIsTheMostAnteriorMidSagittalPointOfTheForehead) {
    Subject s = makeBodySubject(bodyPreset("female-average"), posePreset("standard"), {kVoxel, 3});
    openvdb::Vec3d g = s.landmark("glabella")->position;
    EXPECT_NEAR(g[0], 0, 1e-3) << "on the mid-sagittal plane";
    double front = -1;
    for (std::size_t i = 0; i < s.mesh.vertexCount(); ++i) {
        const auto& v = s.mesh.positions[i];
        if (s.mesh.labels[i] == int(BodyPart::Head) && std::abs(v[0]) < 0.01 && std::abs(v[2] - g[2]) < 0.005)
            front = std::max(front, double(v[1]));
    }
    EXPECT_NEAR(g[1], front, 1e-3) << "the most anterior head point within 5 mm of its level";
    // Between the brows: about 10 cm under the vertex (half the ANSUR II head height, 0.13 of stature).
    EXPECT_NEAR((s.stature - g[2]) / s.stature, 0.065, 0.01);
}

TEST(BodyLandmarks, PternionToAkropodionIsTheFootLength) {
    for (const std::string& preset : {std::string("female-average"), std::string("male-obese")}) {
        for (const char* pose : {"standard", "legs-apart"}) {
            BodyShape b(bodyPreset(preset), posePreset(pose));
            std::vector<Landmark> lm = b.landmarks();
            double footLength = footRatio(b.parameters().sex) * b.parameters().stature;
            for (const char* sfx : {"_l", "_r"}) {
                openvdb::Vec3d heel = at(lm, std::string("pternion") + sfx),
                               toe = at(lm, std::string("akropodion") + sfx);
                EXPECT_NEAR((toe - heel).length(), footLength, 0.003) << preset << " " << pose << sfx;
                std::printf("%-15s %-10s %s foot length %+.2f mm from the model's\n", preset.c_str(), pose, sfx,
                            1e3 * ((toe - heel).length() - footLength));
                EXPECT_GT(toe[1] - heel[1], 0.9 * footLength) << "the toes point forward (+y)";
                EXPECT_LT(heel[2], 0.06) << "at the heel, not the Achilles tendon";
            }
            // Toes turn outward: the left foot's toe lies farther left than its heel.
            EXPECT_LT(at(lm, "akropodion_l")[0], at(lm, "pternion_l")[0]) << preset << " " << pose;
        }
    }
}

// The crotch is where a ray down the midline leaves the body; with the thighs touching that ray
// never leaves them (it used to end on the floor, z = 0). There it is where the midline passes
// from the trunk into the legs, which must lie near the same body's crotch with its legs apart
// (measured: +8 mm obese female, +20 mm obese male, +15 mm average male, on the skin front or
// back of the contact; the thighs meet above the apex of the gap they leave apart).
TEST(BodyLandmarks, CrotchOfTouchingLegsIsAtTheTopOfTheirContact) {
    for (const char* preset : {"female-obese", "male-obese", "male-average"}) {
        BodyShape apart(bodyPreset(preset), posePreset("standard")),
            touching(bodyPreset(preset), posePreset("legs-touching"));
        const std::vector<Landmark> a = apart.landmarks(), t = touching.landmarks();
        ASSERT_TRUE(has(a, "crotch") && has(t, "crotch")) << preset;
        double za = at(a, "crotch")[2], zt = at(t, "crotch")[2];
        std::printf("  %s: crotch %.3f m with the legs touching, %.3f m standard\n", preset, zt, za);
        EXPECT_NEAR(zt, za, 0.03) << preset;
        EXPECT_LT(std::abs(touching.distance(at(t, "crotch"))), 1e-3) << preset; // m: on the skin
    }
}

// An ANSUR draw whose trunk is narrower at the iliospinale height than the survey's pelvis (0.12 m
// either side at 0.966 m) still has both spines: on the skin, at the Phantom's height fraction, in
// front of the crest points and medial to them, as in every preset. Legs apart: the pose that lost them.
TEST(BodyLandmarks, ANarrowTrunkStillHasItsIliospinalia) {
    const BodyShape shape(drawAnsurBody(Sex::Male, 2012), posePreset("legs-apart"));
    const std::vector<Landmark> lm = shape.landmarks();
    const double h = stature(lm);
    for (const char* sfx : {"_l", "_r"}) {
        ASSERT_TRUE(has(lm, std::string("iliospinale") + sfx)) << sfx;
        const openvdb::Vec3d spine = at(lm, std::string("iliospinale") + sfx),
                             crestPoint = at(lm, std::string("iliocristale") + sfx);
        EXPECT_LT(std::abs(shape.distance(spine)), 1e-3) << sfx; // m
        EXPECT_NEAR(spine[2] / h, kIliospinaleRatio.mean, 4 * kIliospinaleRatio.sd) << sfx;
        EXPECT_GT(spine[1], crestPoint[1] + 0.03) << sfx;
        EXPECT_GT(std::abs(crestPoint[0]), std::abs(spine[0])) << sfx;
    }
}
