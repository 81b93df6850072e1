#include "nodes/stats/table.h"

#include "tests/nodes/stats/support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace soma::stats;
namespace t = soma::stats::test;

namespace {

std::string writeText(const std::string& name, const std::string& text) {
    const std::string path = t::tempDir() + "/" + name;
    std::ofstream(path) << text;
    return path;
}

std::string errorOf(const std::string& path, bool wide = true) {
    try {
        if (wide)
            readWideCsv(path);
        else
            readLongCsv(path);
    } catch (const StatsError& e) {
        return e.what();
    }
    return "(no error)";
}

} // namespace

TEST(WideCsv, ReadsValuesAndReportsMissing) {
    const std::string path = writeText("wide.csv", "subject,waist_cm,hip_cm\n"
                                                   "S1,80.5,98.0\n"
                                                   "S2,,101.2\n"
                                                   "\"S,3\",NA,99.9\n"
                                                   "S4,77.0,n/a\r\n"
                                                   "S5,90.25,104\n");
    const WideTable w = readWideCsv(path);
    ASSERT_EQ(w.subjects.size(), 5U);
    EXPECT_EQ(w.subjects[2], "S,3");
    EXPECT_EQ(w.columns, (std::vector<std::string>{"waist_cm", "hip_cm"}));
    EXPECT_DOUBLE_EQ(w.values(4, 0), 90.25);
    ASSERT_EQ(w.missing.size(), 3U);
    EXPECT_EQ(w.missing[0].line, 3U);
    EXPECT_EQ(w.missing[0].column, "waist_cm");
    EXPECT_EQ(w.missing[0].subject, "S2");
    EXPECT_EQ(w.missing[2].line, 5U);
    EXPECT_EQ(w.missing[2].column, "hip_cm");

    const CompleteCases listwise = listwiseComplete(w);
    EXPECT_EQ(listwise.subjects, (std::vector<std::string>{"S1", "S5"}));
    EXPECT_EQ(listwise.excludedSubjects, (std::vector<std::string>{"S2", "S,3", "S4"}));
    const PairedSample pairwise = pairwiseComplete(w, "hip_cm", "hip_cm");
    EXPECT_EQ(pairwise.x.size(), 4);
}

TEST(WideCsv, ErrorsNameFileLineAndColumn) {
    const std::string bad = writeText("bad.csv", "subject,waist_cm\nS1,80\nS2,8O.5\n");
    EXPECT_EQ(errorOf(bad), bad + ":3: column 'waist_cm': not a number: '8O.5'");
    const std::string ragged = writeText("ragged.csv", "subject,a,b\nS1,1,2\nS2,1\n");
    EXPECT_EQ(errorOf(ragged), ragged + ":3: expected 3 fields, got 2");
    const std::string repeated = writeText("repeated.csv", "subject,a\nS1,1\nS2,2\nS1,3\n");
    EXPECT_EQ(errorOf(repeated), repeated + ":4: column 'subject': subject 'S1' repeated (first on line 2)");
    try {
        CsvOptions o;
        o.columns = {"nope"};
        readWideCsv(bad, o);
        FAIL();
    } catch (const TableError& e) {
        EXPECT_EQ(e.line(), 1U);
        EXPECT_EQ(e.column(), "nope");
    }
    EXPECT_NE(errorOf(t::tempDir() + "/absent.csv").find("cannot open"), std::string::npos);
}

TEST(LongCsv, PivotsByRaterAndTrial) {
    std::string text = "Subject,Measurement,Rater,Trial,Value\n";
    for (int s = 1; s <= 4; ++s)
        for (const char* r : {"A", "B"})
            for (int trial = 1; trial <= 2; ++trial)
                text += "P" + std::to_string(s) + ",waist," + r + "," + std::to_string(trial) + "," +
                        std::to_string(80 + s + (r[0] == 'B') * 0.5 + trial * 0.1) + "\n";
    text += "P5,waist,A,1,NA\n";
    const LongTable l = readLongCsv(writeText("long.csv", text));
    EXPECT_EQ(l.measurements(), std::vector<std::string>{"waist"});
    EXPECT_EQ(l.raters(), (std::vector<std::string>{"A", "B"}));
    ASSERT_EQ(l.missing.size(), 1U);
    EXPECT_EQ(l.missing[0].line, 18U);
    const WideTable byRater = l.byRater("waist", "1");
    EXPECT_EQ(byRater.columns, (std::vector<std::string>{"A", "B"}));
    EXPECT_EQ(byRater.subjects.size(), 5U);
    EXPECT_NEAR(byRater.values(1, 1), 82.6, 1e-12);
    // P5: A is NA (line 18), B has no row at all (line 0).
    ASSERT_EQ(byRater.missing.size(), 2U);
    EXPECT_EQ(listwiseComplete(byRater).excludedSubjects, std::vector<std::string>{"P5"});
    const WideTable byTrial = l.byTrial("waist", "B");
    EXPECT_EQ(byTrial.columns, (std::vector<std::string>{"1", "2"}));
    EXPECT_NEAR(byTrial.values(0, 1), 81.7, 1e-12);
}

TEST(LongCsv, ErrorsNameFileLineAndColumn) {
    const std::string noRater = writeText("norater.csv", "subject,measurement,value\nS1,waist,80\n");
    EXPECT_NE(errorOf(noRater, false).find(noRater + ":1: column 'rater'"), std::string::npos);
    const std::string dup =
        writeText("dup.csv", "subject,measurement,method,value\nS1,waist,scan,80\nS1,waist,scan,81\n");
    EXPECT_NE(errorOf(dup, false).find(dup + ":3: repeated observation"), std::string::npos);
    const std::string bad = writeText("badlong.csv", "subject,measurement,method,value\nS1,waist,scan,eighty\n");
    EXPECT_EQ(errorOf(bad, false), bad + ":2: column 'value': not a number: 'eighty'");
}

TEST(Subjects, MismatchBetweenFilesIsReported) {
    const WideTable scan = readWideCsv(writeText("scan.csv", "subject,waist\nS1,80\nS2,81\nS3,82\nS4,90\n"));
    const WideTable tape = readWideCsv(writeText("tape.csv", "subject,waist\nS2,80.5\nS1,79.6\nS4,89\nS9,70\n"));
    try {
        alignSubjects(scan, tape, SubjectMatching::Strict);
        FAIL() << "strict matching accepted a mismatch";
    } catch (const StatsError& e) {
        EXPECT_EQ(std::string(e.what()), "subjects differ between " + scan.source + " and " + tape.source +
                                             ": only in " + scan.source + ": S3; only in " + tape.source + ": S9");
    }
    SubjectMismatch m;
    const auto [a, b] = alignSubjects(scan, tape, SubjectMatching::Intersect, &m);
    EXPECT_EQ(m.onlyInFirst, std::vector<std::string>{"S3"});
    EXPECT_EQ(m.onlyInSecond, std::vector<std::string>{"S9"});
    EXPECT_EQ(a.subjects, (std::vector<std::string>{"S1", "S2", "S4"}));
    EXPECT_EQ(b.subjects, a.subjects);
    EXPECT_DOUBLE_EQ(b.values(0, 0), 79.6); // rows re-ordered to match
}
