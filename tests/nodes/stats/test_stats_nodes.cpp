// The stats nodes through the real engine (YAML -> parsePipeline -> Evaluator -> disk cache)
// on the Shrout & Fleiss (1979) example, checked against its published ICCs and against
// statistics computed here from first principles.
#include "graph/evaluator.h"
#include "nodes/register.h"
#include "nodes/values/table_value.h"

#include "tests/nodes/stats/support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>

using namespace soma;
namespace fs = std::filesystem;

namespace {

std::string exampleFile() { return stats::test::sharedDataDir() + "/stats/shrout_fleiss_1979.csv"; }

// Shrout & Fleiss (1979), Table 2: 6 targets x 4 judges.
const double kRatings[6][4] = {{9, 2, 5, 8}, {6, 1, 3, 2}, {8, 4, 6, 8}, {7, 1, 2, 6}, {10, 5, 6, 9}, {6, 2, 4, 7}};

class StatsNodes : public ::testing::Test {
protected:
    StatsNodes() : cacheDir(fs::path(stats::test::tempDir()) / ("cache-" + std::string(testName()))) {
        fs::remove_all(cacheDir);
        nodes::registerAll(registries);
    }
    static const char* testName() { return ::testing::UnitTest::GetInstance()->current_test_info()->name(); }

    graph::RunResult run(const std::string& yaml) {
        graph::Pipeline p = graph::parsePipeline(yaml, "p.yaml", cacheDir, registries.nodes);
        graph::DiskCache disk(cacheDir);
        graph::MemoryCache memory(1 << 20);
        graph::FileHashes files;
        graph::Evaluator evaluator(p, registries.values, &disk, &memory, files);
        return evaluator.run({});
    }
    static const nodes::Table& table(const graph::RunResult& r, const std::string& port) {
        return graph::valueAs<nodes::TableValue>(r.values.at(port))->table();
    }
    std::string pipeline(const std::string& body) const {
        return "pipeline: sf\nnodes:\n  data: {type: io.read_table, params: {path: '" + exampleFile() + "'}}\n" + body;
    }

    fs::path cacheDir;
    graph::Registries registries;
};

double meanOf(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

std::vector<double> judge(int j) {
    std::vector<double> v;
    for (const auto& row : kRatings) v.push_back(row[j]);
    return v;
}

double pearsonR(const std::vector<double>& x, const std::vector<double>& y) {
    double mx = meanOf(x), my = meanOf(y), sxy = 0, sxx = 0, syy = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx), syy += (y[i] - my) * (y[i] - my);
    return sxy / std::sqrt(sxx * syy);
}

// The six ICCs from the two-way ANOVA mean squares, Shrout & Fleiss (1979), Table 3.
std::map<std::string, double> iccFromAnova() {
    const double n = 6, k = 4;
    double grand = 0;
    std::vector<double> rowMean(6, 0), colMean(4, 0);
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 4; ++j)
            grand += kRatings[i][j] / 24, rowMean[i] += kRatings[i][j] / k, colMean[j] += kRatings[i][j] / n;
    double ssRows = 0, ssCols = 0, ssTotal = 0;
    for (int i = 0; i < 6; ++i) ssRows += k * (rowMean[i] - grand) * (rowMean[i] - grand);
    for (int j = 0; j < 4; ++j) ssCols += n * (colMean[j] - grand) * (colMean[j] - grand);
    for (const auto& row : kRatings)
        for (double x : row) ssTotal += (x - grand) * (x - grand);
    double bms = ssRows / (n - 1), jms = ssCols / (k - 1), ems = (ssTotal - ssRows - ssCols) / ((n - 1) * (k - 1));
    double wms = (ssTotal - ssRows) / (n * (k - 1));
    return {{"ICC1", (bms - wms) / (bms + (k - 1) * wms)},
            {"ICC2", (bms - ems) / (bms + (k - 1) * ems + k * (jms - ems) / n)},
            {"ICC3", (bms - ems) / (bms + (k - 1) * ems)},
            {"ICC1k", (bms - wms) / bms},
            {"ICC2k", (bms - ems) / (bms + (jms - ems) / n)},
            {"ICC3k", (bms - ems) / bms}};
}

} // namespace

TEST_F(StatsNodes, ReliabilityGivesThePublishedIccs) {
    if (!fs::exists(exampleFile())) GTEST_SKIP() << "Shrout-Fleiss example not found at " << exampleFile();
    graph::RunResult r =
        run(pipeline("  rel: {type: stats.reliability, in: {table: data.table}, params: {measurement: rating}}\n"
                     "outputs: [rel.summary, rel.icc, rel.pairs]\n"));
    ASSERT_TRUE(r.ok) << r.error;
    const nodes::Table& s = table(r, "rel.summary");
    ASSERT_EQ(s.rowCount(), 1u);
    EXPECT_EQ(s.text("measurement")[0], "rating");
    EXPECT_EQ(s.numbers("n")[0], 6);
    EXPECT_EQ(s.numbers("raters")[0], 4);
    // Shrout & Fleiss (1979), Table 4, to their two decimals; and to 1e-12 of the ANOVA formulas.
    const std::map<std::string, double> published = {{"ICC1", 0.17},  {"ICC2", 0.29},  {"ICC3", 0.71},
                                                     {"ICC1k", 0.44}, {"ICC2k", 0.62}, {"ICC3k", 0.91}};
    const std::map<std::string, double> exact = iccFromAnova();
    for (const auto& [form, value] : published) {
        double ours = s.numbers(form)[0];
        EXPECT_NEAR(std::round(ours * 100) / 100, value, 1e-12) << form << " = " << ours;
        EXPECT_NEAR(ours, exact.at(form), 1e-12) << form;
    }
    EXPECT_NEAR(s.numbers("alpha")[0], exact.at("ICC3k"), 1e-12); // alpha equals ICC(3,k)
    EXPECT_TRUE(std::isnan(s.numbers("r")[0]));                   // four raters: r is per pair
    EXPECT_EQ(table(r, "rel.icc").rowCount(), 6u);
    EXPECT_EQ(table(r, "rel.icc").text("form")[1], "ICC(2,1)");
    const nodes::Table& pairs = table(r, "rel.pairs");
    ASSERT_EQ(pairs.rowCount(), 6u);
    EXPECT_NEAR(pairs.numbers("r")[0], pearsonR(judge(0), judge(1)), 1e-12);
    EXPECT_NEAR(pairs.numbers("mean_difference")[0], meanOf(judge(0)) - meanOf(judge(1)), 1e-12);
}

TEST_F(StatsNodes, ResultsComeBackExactlyFromTheDiskCache) {
    if (!fs::exists(exampleFile())) GTEST_SKIP() << "Shrout-Fleiss example not found";
    const std::string yaml =
        pipeline("  rel: {type: stats.reliability, in: {table: data.table}}\noutputs: [rel.icc]\n");
    graph::RunResult first = run(yaml);
    ASSERT_TRUE(first.ok) << first.error;
    graph::RunResult second = run(yaml);
    ASSERT_TRUE(second.ok) << second.error;
    EXPECT_EQ(second.nodes.at("rel").state, graph::NodeState::DiskHit);
    EXPECT_TRUE(table(first, "rel.icc") == table(second, "rel.icc"));
}

TEST_F(StatsNodes, AgreementOfTwoJudges) {
    if (!fs::exists(exampleFile())) GTEST_SKIP() << "Shrout-Fleiss example not found";
    graph::RunResult r = run(pipeline("  agree: {type: stats.agreement, in: {a: data.table},\n"
                                      "          params: {a_column: judge1, b_column: judge2, allowable_error: 6}}\n"
                                      "  loose: {type: stats.agreement, in: {a: data.table},\n"
                                      "          params: {a_column: judge2, b_column: judge4, allowable_error: 10}}\n"
                                      "outputs: [agree.agreement, loose.agreement]\n"));
    ASSERT_TRUE(r.ok) << r.error;
    const nodes::Table& a = table(r, "agree.agreement");
    std::vector<double> d;
    for (const auto& row : kRatings) d.push_back(row[0] - row[1]);
    double bias = meanOf(d), ss = 0;
    for (double x : d) ss += (x - bias) * (x - bias);
    double sd = std::sqrt(ss / 5);
    EXPECT_NEAR(a.numbers("bias")[0], bias, 1e-12);
    EXPECT_NEAR(a.numbers("sd_difference")[0], sd, 1e-12);
    EXPECT_NEAR(a.numbers("loa_lower")[0], bias - 1.959963984540054 * sd, 1e-9);
    EXPECT_NEAR(a.numbers("loa_upper")[0], bias + 1.959963984540054 * sd, 1e-9);
    // t_{0.975, 5} = 2.570581835636314: the bias CI is 3.94 .. 6.39, inside +/- 6? No: 6.39 > 6.
    EXPECT_NEAR(a.numbers("bias_ci_upper")[0], bias + 2.570581835636314 * sd / std::sqrt(6.0), 1e-9);
    EXPECT_EQ(a.text("iso_20685")[0], "fail");
    EXPECT_NEAR(a.numbers("r")[0], pearsonR(judge(0), judge(1)), 1e-12);
    EXPECT_EQ(table(r, "loose.agreement").text("iso_20685")[0], "pass");
}

TEST_F(StatsNodes, CorrelateDescriptorsWithReferences) {
    if (!fs::exists(exampleFile())) GTEST_SKIP() << "Shrout-Fleiss example not found";
    graph::RunResult r =
        run(pipeline("  corr: {type: stats.correlate, in: {descriptors: data.table, reference: data.table},\n"
                     "         params: {descriptors: 'judge1, judge2', references: 'judge3,judge4'}}\n"
                     "outputs: [corr.correlations, corr.matrix, corr.regressions]\n"));
    ASSERT_TRUE(r.ok) << r.error;
    const nodes::Table& c = table(r, "corr.correlations");
    ASSERT_EQ(c.rowCount(), 4u);
    EXPECT_EQ(c.text("descriptor")[0], "judge1");
    EXPECT_EQ(c.text("reference")[0], "judge3");
    EXPECT_NEAR(c.numbers("r")[0], pearsonR(judge(0), judge(2)), 1e-12);
    const nodes::Table& m = table(r, "corr.matrix");
    EXPECT_NEAR(m.numbers("judge4")[1], pearsonR(judge(1), judge(3)), 1e-12);
    // Least squares: slope = r sy / sx.
    const nodes::Table& g = table(r, "corr.regressions");
    auto sdOf = [](const std::vector<double>& v) {
        double mu = meanOf(v), ss = 0;
        for (double x : v) ss += (x - mu) * (x - mu);
        return std::sqrt(ss / double(v.size() - 1));
    };
    EXPECT_NEAR(g.numbers("slope")[0], pearsonR(judge(0), judge(2)) * sdOf(judge(2)) / sdOf(judge(0)), 1e-12);
}

TEST_F(StatsNodes, TooFewSubjectsFailsTheNodeWithAClearMessage) {
    fs::path csv = fs::path(stats::test::tempDir()) / "two_subjects.csv";
    std::ofstream(csv) << "subject,a,b\n1,3,4\n2,5,7\n";
    graph::RunResult r =
        run("pipeline: few\nnodes:\n  data: {type: io.read_table, params: {path: '" + csv.string() +
            "'}}\n  rel: {type: stats.reliability, in: {table: data.table}}\noutputs: [rel.summary]\n");
    ASSERT_FALSE(r.ok);
    EXPECT_NE(r.error.find("rel"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("needs at least 3 subjects, got 2"), std::string::npos) << r.error;
}

TEST_F(StatsNodes, EveryParameterIsDocumented) {
    for (const char* name : {"io.read_table", "stats.reliability", "stats.agreement", "stats.correlate"}) {
        const graph::NodeType* t = registries.nodes.find(name);
        ASSERT_NE(t, nullptr) << name;
        EXPECT_FALSE(t->doc.empty());
        for (const auto& p : t->params) EXPECT_FALSE(p.doc.empty()) << name << "." << p.name;
        for (const auto& p : t->outputs) EXPECT_FALSE(p.doc.empty()) << name << "." << p.name;
    }
    EXPECT_EQ(registries.commands.count("stats"), 1u);
    EXPECT_EQ(registries.inspectors.count(".csv"), 1u);
}
