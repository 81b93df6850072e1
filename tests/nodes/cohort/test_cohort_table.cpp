// The cohort table: one row a manifest row, its status, the carried columns, BMI and each
// subject's one-row tables, against the values written into the subjects' folders.
#include "nodes/cohort/cohort_table.h"

#include "graph/run_record.h"
#include "tests/graph/per_test_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace soma::nodes::cohort {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class CohortTableTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = test::perTestDir("soma-cohort-table-");
        fs::create_directories(dir_);
        for (const char* f : {"a.ply", "b.ply", "c.ply"}) std::ofstream(dir_ / f) << "x\n";
        std::ofstream(dir_ / "manifest.csv") << "subject,file,weight [kg],stature [m],tape [cm]\n"
                                                "a,a.ply,80,1.6,90\nb,b.ply,,1.7,\nc,c.ply,60,1.5,70\n";
        manifest_ = readManifest(dir_ / "manifest.csv");
    }
    void TearDown() override { fs::remove_all(dir_); }

    /// A subject's folder as runSubjects leaves it: subject.json and the run's record and tables.
    void subject(const std::string& id, const std::string& status, const std::map<std::string, Table>& tables,
                 const std::string& error = "") {
        const fs::path results = dir_ / "out/subjects" / id / "pipe";
        fs::create_directories(results);
        json record = {{"id", "run-" + id}, {"status", status}, {"outputs", json::object()}};
        for (const auto& [output, table] : tables) {
            writeTableCsv(results / (output + ".csv"), table);
            record["outputs"][output + ".csv"] = {{"output", output}, {"key", "k"}};
        }
        graph::writeRunRecord(results, record);
        std::ofstream(dir_ / "out/subjects" / id / "subject.json")
            << json{{"subject", id}, {"status", status}, {"error", error}, {"results", "subjects/" + id + "/pipe"}};
    }
    static Table summary(double waist, double stature, const std::string& issues) {
        Table t;
        t.addText("subject", {"ignored"}).addNumbers("waist_girth", "m", {waist}).addNumbers("stature", "m", {stature});
        t.addNumbers("reliable", "", {issues.empty() ? 1.0 : 0.0}).addText("issues", {issues});
        return t;
    }
    static Table profile() { // more than one row: never merged
        Table t;
        t.addNumbers("height", "m", {0.1, 0.2});
        return t;
    }
    fs::path dir_;
    Manifest manifest_;
};

TEST_F(CohortTableTest, EachSubjectsOneRowTablesLandInItsRowUnderIsoNames) {
    subject("a", "ok", {{"trunk.summary", summary(0.91, 1.61, "")}, {"trunk.profile", profile()}});
    subject("b", "failed", {}, "node 'remesh' failed: a balloon");
    subject("c", "ok", {{"trunk.summary", summary(0.72, 1.49, "waist_level: too low")}});
    Table t = mergeCohort(manifest_, dir_ / "out", {"trunk.summary", "trunk.profile"});
    ASSERT_EQ(t.rowCount(), 3u);
    EXPECT_EQ(t.text("subject"), (std::vector<std::string>{"a", "b", "c"}));
    EXPECT_EQ(t.text("status"), (std::vector<std::string>{"ok", "failed", "ok"}));
    EXPECT_EQ(t.text("error")[1], "node 'remesh' failed: a balloon");
    // ISO 7250-1's name; the manifest's stature keeps its name, the measured one is prefixed.
    EXPECT_EQ(t.column("waist_circumference").unit, "m");
    EXPECT_EQ(t.numbers("waist_circumference")[0], 0.91);
    EXPECT_TRUE(std::isnan(t.numbers("waist_circumference")[1])); // failed: nothing, not an earlier run's
    EXPECT_EQ(t.numbers("waist_circumference")[2], 0.72);
    EXPECT_EQ(t.numbers("stature")[0], 1.6);
    EXPECT_EQ(t.numbers("trunk.summary.stature")[0], 1.61);
    EXPECT_EQ(t.text("issues")[2], "waist_level: too low");
    EXPECT_EQ(t.numbers("tape")[2], 70);
    EXPECT_FALSE(t.has("height")); // trunk.profile has two rows
    // BMI = weight / stature^2 where both are given.
    EXPECT_DOUBLE_EQ(t.numbers("bmi")[0], 80 / (1.6 * 1.6));
    EXPECT_TRUE(std::isnan(t.numbers("bmi")[1]));
    EXPECT_DOUBLE_EQ(t.numbers("bmi")[2], 60 / (1.5 * 1.5));
}

TEST_F(CohortTableTest, ASubjectNotRunYetIsSaidSoWithoutValues) {
    subject("a", "ok", {{"trunk.summary", summary(0.91, 1.61, "")}});
    Table t = mergeCohort(manifest_, dir_ / "out", {"trunk.summary"});
    EXPECT_EQ(t.text("status"), (std::vector<std::string>{"ok", "not run", "not run"}));
    EXPECT_TRUE(std::isnan(t.numbers("waist_circumference")[2]));
}

TEST_F(CohortTableTest, AnOutputAskedForByNameMustBeAOneRowTable) {
    subject("a", "ok", {{"trunk.profile", profile()}});
    EXPECT_NO_THROW(mergeCohort(manifest_, dir_ / "out", {"trunk.profile"}));
    try {
        mergeCohort(manifest_, dir_ / "out", {"trunk.profile"}, true);
        FAIL() << "a two-row table merged";
    } catch (const CohortError& e) {
        EXPECT_NE(std::string(e.what()).find("trunk.profile.csv has 2 rows"), std::string::npos) << e.what();
    }
}

TEST_F(CohortTableTest, ADamagedResultsFileIsNamed) {
    subject("a", "ok", {{"trunk.summary", summary(0.91, 1.61, "")}});
    std::ofstream(dir_ / "out/subjects/a/pipe/trunk.summary.csv") << "waist_girth [m]\n\"unterminated\n";
    try {
        mergeCohort(manifest_, dir_ / "out", {"trunk.summary"});
        FAIL() << "a damaged table merged";
    } catch (const CohortError& e) {
        EXPECT_NE(std::string(e.what()).find("subject a:"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("trunk.summary.csv"), std::string::npos) << e.what();
    }
}

TEST(Iso7250Names, OursMapToTheStandardsWhereItHasTheMeasurement) {
    EXPECT_EQ(iso7250Name("hip_girth"), "hip_circumference");
    EXPECT_EQ(iso7250Name("stature"), "stature");
    EXPECT_EQ(iso7250Name("ap_max"), "ap_max");
}

} // namespace
} // namespace soma::nodes::cohort
