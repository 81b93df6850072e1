// The manifest reader: what it takes from each row, and each bad row refused by its line.
#include "nodes/cohort/manifest.h"

#include "tests/graph/per_test_dir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace soma::nodes::cohort {
namespace {

namespace fs = std::filesystem;

class ManifestTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = test::perTestDir("soma-manifest-");
        fs::create_directories(dir_ / "scans");
        for (const char* f : {"scans/a.ply", "scans/b.obj", "scans/a.lnd"}) std::ofstream(dir_ / f) << "x\n";
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path write(const std::string& text) {
        std::ofstream(dir_ / "manifest.csv") << text;
        return dir_ / "manifest.csv";
    }
    /// Whether readManifest refuses `text` with a message that holds `expected`.
    ::testing::AssertionResult refused(const std::string& text, const std::string& expected) {
        try {
            readManifest(write(text));
        } catch (const CohortError& e) {
            if (std::string(e.what()).find(expected) != std::string::npos) return ::testing::AssertionSuccess();
            return ::testing::AssertionFailure() << "refused, but with: " << e.what();
        }
        return ::testing::AssertionFailure() << "accepted:\n" << text;
    }
    fs::path dir_;
};

TEST_F(ManifestTest, ReadsEachRowWithItsFileMadeAbsoluteAndItsUnitsConverted) {
    Manifest m = readManifest(write("subject,file,units,up,sex,weight [kg],stature [cm],landmarks,tape_waist [cm]\n"
                                    "s01,scans/a.ply,mm,-y,F,61.5,165,scans/a.lnd,78\n"
                                    "s02,scans/b.obj,,,,,,,\n"));
    ASSERT_EQ(m.rows.size(), 2u);
    const ManifestRow& a = m.rows[0];
    EXPECT_EQ(a.subject, "s01");
    EXPECT_EQ(a.file, (dir_ / "scans/a.ply").lexically_normal());
    EXPECT_EQ(a.units, "mm");
    EXPECT_EQ(a.up, "-y");
    EXPECT_EQ(a.sex, "f");
    EXPECT_DOUBLE_EQ(a.weightKg, 61.5);
    EXPECT_DOUBLE_EQ(a.statureM, 1.65); // 165 cm
    EXPECT_EQ(a.landmarks, (dir_ / "scans/a.lnd").lexically_normal());
    EXPECT_EQ(a.line, 2u);
    const ManifestRow& b = m.rows[1];
    EXPECT_EQ(b.units, "auto");
    EXPECT_EQ(b.up, "auto");
    EXPECT_EQ(b.weightKg, 0);
    EXPECT_TRUE(b.landmarks.empty());
    EXPECT_EQ(b.line, 3u);
    // Carried: sex, weight, stature (kg and m) and the lab's own column, as it is.
    ASSERT_TRUE(m.carried.has("tape_waist"));
    EXPECT_EQ(m.carried.column("tape_waist").unit, "cm");
    EXPECT_DOUBLE_EQ(m.carried.numbers("tape_waist")[0], 78);
    EXPECT_EQ(m.carried.column("stature").unit, "m");
    EXPECT_DOUBLE_EQ(m.carried.numbers("stature")[0], 1.65);
    EXPECT_TRUE(std::isnan(m.carried.numbers("weight")[1]));
    EXPECT_FALSE(m.carried.has("file"));
    EXPECT_FALSE(m.carried.has("units"));
}

TEST_F(ManifestTest, NumericSubjectIdsStayIds) {
    Manifest m = readManifest(write("subject,file\n7,scans/a.ply\n8,scans/b.obj\n"));
    EXPECT_EQ(m.rows[0].subject, "7");
    EXPECT_EQ(m.rows[1].subject, "8");
}

TEST_F(ManifestTest, RefusesAMissingScanFileNamingItsLine) {
    EXPECT_TRUE(refused("subject,file\ns01,scans/a.ply\ns02,scans/missing.ply\n",
                        "manifest.csv:3: file 'scans/missing.ply' does not exist"));
}

TEST_F(ManifestTest, RefusesAnUnknownUnitNamingItsLineAndTheUnitsThereAre) {
    EXPECT_TRUE(refused("subject,file,units\ns01,scans/a.ply,inch\n",
                        "manifest.csv:2: units 'inch' is not one of auto, mm, cm, dm, m"));
}

TEST_F(ManifestTest, RefusesAnUnknownUpAxis) {
    EXPECT_TRUE(refused("subject,file,up\ns01,scans/a.ply,w\n", "manifest.csv:2: up 'w' is not one of"));
}

TEST_F(ManifestTest, RefusesARepeatedSubjectNamingBothLines) {
    EXPECT_TRUE(refused("subject,file\ns01,scans/a.ply\ns02,scans/b.obj\ns01,scans/b.obj\n",
                        "manifest.csv:4: subject 's01' is already on line 2"));
}

TEST_F(ManifestTest, RefusesASubjectIdThatCannotNameAFolder) {
    for (const char* id : {"../x", "a b", ".hidden", "\"\""})
        EXPECT_TRUE(refused(std::string("subject,file\n") + id + ",scans/a.ply\n", "manifest.csv:2: subject id"));
}

TEST_F(ManifestTest, RefusesAManifestWithoutAFileColumnListingItsColumns) {
    EXPECT_TRUE(refused("subject,scan\ns01,scans/a.ply\n", "manifest.csv:1: no 'file' column (a manifest needs "
                                                           "subject and file; it has subject, scan)"));
}

TEST_F(ManifestTest, RefusesAStatureOrWeightNoAdultHas) {
    // 165 cm written as metres; a weight in grams' range; pounds.
    EXPECT_TRUE(refused("subject,file,stature [m]\ns01,scans/a.ply,165\n", "manifest.csv:2: stature [m] 165"));
    EXPECT_TRUE(refused("subject,file,weight [kg]\ns01,scans/a.ply,0.5\n", "manifest.csv:2: weight [kg] 0.5"));
    EXPECT_TRUE(refused("subject,file,weight [lb]\ns01,scans/a.ply,150\n", "weight unit 'lb' is not kg"));
}

TEST_F(ManifestTest, RefusesAnEmptyManifestAndABrokenRow) {
    EXPECT_TRUE(refused("subject,file\n", "manifest.csv:2: no subjects"));
    EXPECT_TRUE(refused("subject,file\ns01,scans/a.ply,extra\n", "manifest.csv:2"));
}

} // namespace
} // namespace soma::nodes::cohort
