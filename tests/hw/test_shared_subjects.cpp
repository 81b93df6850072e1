// MakeHuman and SMPL bodies from ../shared/data (skipped with a message when it is absent).
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "hw/subjects/mesh_subjects.h"

#include "tests/hw/hw_test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

using namespace soma::hw;

namespace {

std::string data() { return test::sharedDataWith("makehuman"); }
#define REQUIRE_SHARED_DATA() SOMA_SKIP_WITHOUT_SHARED_DATA(data(), "MakeHuman/SMPL")

/// The MakeHuman bodies whose landmarks are checked against ANSUR II, with their sex: the average
/// woman and man at rest and the obese woman with her arms relaxed.
struct MakeHumanCase {
    MakeHumanBuild build;
    const char* pose;
    bool male;
};
const MakeHumanCase kMakeHumanBodies[] = {
    {{0, 0.5, 0.5}, "rest", false}, {{1, 0.5, 0.5}, "rest", true}, {{0, 0.5, 1.0}, "arms-relaxed", false}};

} // namespace

TEST(MakeHumanSubject, AverageFemaleIsAWatertightAdult) {
    REQUIRE_SHARED_DATA();
    Subject s = makeHumanSubject(data(), {0, 0.5, 0.5});
    EXPECT_EQ(s.mesh.vertexCount(), 13380u);
    EXPECT_EQ(scanStatistics(s.mesh).boundaryEdges, 0u) << "the body group is watertight";
    EXPECT_GT(s.stature, 1.55); // the base mesh is 1.666 m; the female targets shorten it
    EXPECT_LT(s.stature, 1.70);
}

TEST(MakeHumanSubject, WeightTargetsWidenTheHips) {
    REQUIRE_SHARED_DATA();
    Subject thin = makeHumanSubject(data(), {0, 0.5, 0.0});
    Subject obese = makeHumanSubject(data(), {0, 0.5, 1.0});
    Subject male = makeHumanSubject(data(), {1, 0.5, 0.5});
    double zThin = 0.51 * thin.stature, zObese = 0.51 * obese.stature;
    EXPECT_GT(sectionGirth(obese.mesh, zObese, {BodyPart::Trunk, BodyPart::LegLeft, BodyPart::LegRight}),
              1.05 * sectionGirth(thin.mesh, zThin, {BodyPart::Trunk, BodyPart::LegLeft, BodyPart::LegRight}));
    EXPECT_GT(male.stature, thin.stature);
}

TEST(SmplSubject, WomanStandsAtHerStatureAndScans) {
    REQUIRE_SHARED_DATA();
    Subject s = smplSubject(data() + "/smpl/human_woman.obj");
    EXPECT_NEAR(s.stature, 1.658, 0.005);
    EXPECT_EQ(scanStatistics(s.mesh).boundaryEdges, 0u);
    ScannerParameters sp;
    sp.imageHeight = 100, sp.imageWidth = 54, sp.maxEdge = 0.05;
    Scan scan = scanSubject(s, sp, 3);
    EXPECT_GT(scan.mesh.vertexCount(), 3000u);
}

namespace {

const Landmark* find(const Subject& s, const std::string& name) {
    for (const Landmark& l : s.landmarks)
        if (l.name == name) return &l;
    return nullptr;
}

/// Heights over stature in ANSUR II (mean, SD of the ratio, computed from the public survey:
/// 1,986 women / 4,082 men): acromial, axilla, chest (bust point) and crotch height.
struct Proportion {
    const char* landmark;
    double femaleMean, femaleSd, maleMean, maleSd;
};
constexpr Proportion kAnsurHeights[] = {{"acromion", 0.8198, 0.0087, 0.8203, 0.0096},
                                        {"axilla", 0.7607, 0.0092, 0.7567, 0.0090},
                                        {"nipple", 0.7194, 0.0140, 0.7351, 0.0105},
                                        {"crotch", 0.4802, 0.0151, 0.4815, 0.0141}};

// A body's landmarks lie where a survey population has them: within 4 SD of the ANSUR II mean
// height over stature, and left and right at the same height (within 2 cm) and mirrored in x.
void expectSurveyProportions(const Subject& s, bool male) {
    for (const Proportion& p : kAnsurHeights)
        for (const char* side : {"_l", "_r"}) {
            std::string name = std::string(p.landmark) + (std::string(p.landmark) == "crotch" ? "" : side);
            const Landmark* l = find(s, name);
            ASSERT_NE(l, nullptr) << s.name << ": no " << name;
            double ratio = l->position.z() / s.stature, mean = male ? p.maleMean : p.femaleMean,
                   sd = male ? p.maleSd : p.femaleSd;
            std::cout << s.name << " " << name << " height/stature " << ratio << " (ANSUR " << mean << " +- " << sd
                      << ")\n";
            EXPECT_NEAR(ratio, mean, 4 * sd) << s.name << " " << name;
        }
    for (const char* name : {"acromion", "axilla", "nipple"}) {
        const Landmark *l = find(s, std::string(name) + "_l"), *r = find(s, std::string(name) + "_r");
        ASSERT_TRUE(l && r) << name;
        EXPECT_NEAR(l->position.z(), r->position.z(), 0.02) << s.name << " " << name;
        EXPECT_NEAR(l->position.x(), -r->position.x(), 0.02) << s.name << " " << name;
        EXPECT_GT(l->position.x(), 0) << "left is +x";
    }
    EXPECT_NEAR(find(s, "crotch")->position.x(), 0, 0.025);
}

} // namespace

TEST(MeshSubjectLandmarks, MakeHumanTrunkLandmarksHaveSurveyProportions) {
    REQUIRE_SHARED_DATA();
    for (const MakeHumanCase& c : kMakeHumanBodies)
        expectSurveyProportions(makeHumanSubject(data(), c.build, c.pose), c.male);
}

TEST(MeshSubjectLandmarks, SmplTrunkLandmarksHaveSurveyProportions) {
    REQUIRE_SHARED_DATA();
    // Their nipples are the template's vertices (the man's most anterior chest point is his
    // lower chest, 0.683 of his stature: the geometric rule would miss them).
    expectSurveyProportions(smplSubject(data() + "/smpl/human_woman.obj"), false);
    expectSurveyProportions(smplSubject(data() + "/smpl/human_man.obj"), true);
}

// In the T-pose the wrists lie a span less two hands apart: ANSUR II's (span - 2 hand length)
// over stature (mean +- SD, 1,986 women: 0.797 +- 0.025, 4,082 men: 0.813 +- 0.024), within
// 4 SD; left and right mirror images within 1 cm.
TEST(MeshSubjectLandmarks, SmplWristsAreASpanLessTwoHandsApartAndMirrored) {
    REQUIRE_SHARED_DATA();
    for (bool male : {false, true}) {
        Subject s = smplSubject(data() + (male ? "/smpl/human_man.obj" : "/smpl/human_woman.obj"));
        const Landmark *left = find(s, "wrist_l"), *right = find(s, "wrist_r");
        ASSERT_TRUE(left && right) << s.name;
        openvdb::Vec3d l = left->position, r = right->position;
        double apart = (l - r).length() / s.stature, mean = male ? 0.8129 : 0.7970, sd = male ? 0.0237 : 0.0249;
        std::cout << s.name << " wrist to wrist / stature " << apart << " (ANSUR " << mean << " +- " << sd << ")\n";
        EXPECT_NEAR(apart, mean, 4 * sd) << s.name;
        EXPECT_GT(l.x(), 0) << "left is +x";
        EXPECT_LT((l - openvdb::Vec3d(-r.x(), r.y(), r.z())).length(), 0.01) << s.name;
    }
}

TEST(SmplSubject, AMeshWithAnotherTopologyIsRefusedNamingTheFile) {
    std::string path = ::testing::TempDir() + "/not_smpl.obj";
    std::ofstream(path) << "v 0 0 0\nv 0.3 0 0\nv 0 0 0.3\nv 0 1.7 0\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
    try {
        smplSubject(path);
        FAIL() << "a tetrahedron was taken for an SMPL body";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("6890"), std::string::npos) << e.what();
    }
}

namespace {

// Navel and cervicale heights over stature from ANSUR II (omphalion waist height, cervicale
// height; mean and SD of the ratio, 1,986 women / 4,082 men); the glabella lies on the midline
// of the face, 0.04-0.09 of the stature below the vertex (the tragion is 0.075-0.078 below it
// in ANSUR II, and the brow sits above the ear canal).
void expectMidlineLandmarks(const Subject& s, bool male) {
    struct Ratio {
        const char* name;
        double femaleMean, femaleSd, maleMean, maleSd;
    };
    for (const Ratio& r :
         {Ratio{"navel", 0.6017, 0.0135, 0.6014, 0.0129}, Ratio{"cervicale", 0.8570, 0.0068, 0.8639, 0.0066}}) {
        const Landmark* l = find(s, r.name);
        ASSERT_NE(l, nullptr) << s.name << ": no " << r.name;
        double ratio = l->position.z() / s.stature, mean = male ? r.maleMean : r.femaleMean,
               sd = male ? r.maleSd : r.femaleSd;
        std::cout << s.name << " " << r.name << " height/stature " << ratio << " (ANSUR " << mean << " +- " << sd
                  << ")\n";
        EXPECT_NEAR(ratio, mean, 4 * sd) << s.name << " " << r.name;
        // SMPL's navel is a template vertex, 4.4 / 6.7 mm (woman / man) off the bounding box's middle.
        EXPECT_NEAR(l->position.x(), 0, std::string(r.name) == "navel" ? 0.01 : 0.003) << s.name << " " << r.name;
    }
    const Landmark *glabella = find(s, "glabella"), *vertex = find(s, "vertex");
    ASSERT_TRUE(glabella && vertex) << s.name;
    double below = (vertex->position.z() - glabella->position.z()) / s.stature;
    std::cout << s.name << " glabella below vertex / stature " << below << "\n";
    EXPECT_GT(below, 0.04) << s.name;
    EXPECT_LT(below, 0.09) << s.name;
    EXPECT_LT(glabella->position.y(), find(s, "cervicale")->position.y()) << "the face is in front (-y)";
    EXPECT_LT(find(s, "navel")->position.y(), find(s, "cervicale")->position.y()) << "the navel is in front (-y)";
}

} // namespace

TEST(MeshSubjectLandmarks, NavelCervicaleAndGlabellaOnTheMidline) {
    REQUIRE_SHARED_DATA();
    for (const MakeHumanCase& c : kMakeHumanBodies)
        expectMidlineLandmarks(makeHumanSubject(data(), c.build, c.pose), c.male);
    expectMidlineLandmarks(makeHumanSubject(data(), {1, 0.5, 1.0}, "hands-joined"), true);
    // SMPL's navel is its template's belly-button vertex (the mesh has no pit on its midline).
    expectMidlineLandmarks(smplSubject(data() + "/smpl/human_woman.obj"), false);
    expectMidlineLandmarks(smplSubject(data() + "/smpl/human_man.obj"), true);
}
