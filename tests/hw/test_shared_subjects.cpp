// MakeHuman and SMPL bodies from ../shared/data (skipped with a message when it is absent).
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "hw/subjects/mesh_subjects.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace soma::hw;

namespace {

std::string data() {
    std::string dir = SOMA_SHARED_DATA;
    return std::filesystem::is_directory(dir + "/makehuman") ? dir : std::string();
}

#define REQUIRE_SHARED_DATA()                                                                                   \
    if (data().empty()) GTEST_SKIP() << "shared data not found at " SOMA_SHARED_DATA " (MakeHuman/SMPL tests skipped)"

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
