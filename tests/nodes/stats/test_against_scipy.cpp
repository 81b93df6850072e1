// Every statistic that SciPy computes, compared on the same data. Estimates 1e-6 relative,
// p values 1e-4 relative (the bar); the summary at the end prints the worst seen.
#include "nodes/stats/agreement.h"
#include "nodes/stats/correlation.h"
#include "nodes/stats/descriptive.h"
#include "nodes/stats/normality.h"
#include "nodes/stats/regression.h"
#include "nodes/stats/table.h"
#include "nodes/stats/ttest.h"

#include "tests/nodes/stats/support.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace soma::stats;
namespace t = soma::stats::test;

namespace {

constexpr double kEstimate = 1e-6;
constexpr double kP = 1e-4;
const char* const kEst = "estimate vs SciPy";
const char* const kPv = "p value vs SciPy";

class AgainstScipy : public ::testing::Test {
protected:
    void SetUp() override {
        const auto p = t::pythonWithScipy();
        if (!p) GTEST_SKIP() << "python3 with scipy not found (apt-get install python3-scipy)";
        python = *p;
        const Eigen::MatrixXd waist = t::waistGirths(30, 3, 20240917u);
        rater1 = waist.col(0);
        rater2 = waist.col(1);
        std::tie(scan, tape) = t::scanVsTape(30, 7u);
        csv = t::writeCsv("scipy.csv", {"rater1", "rater2", "scan", "tape"}, {rater1, rater2, scan, tape});
    }
    t::Reference call(const std::string& task, const std::string& args) {
        return t::scipy(python, task + " " + csv + " " + args);
    }
    std::string python, csv;
    Sample rater1, rater2, scan, tape;
};

// A statistic, its p value and its confidence interval against SciPy's keys `prefix` + `stat`,
// "p", "ci_lower" and "ci_upper", labelled "<label> <stat>", "<label> p", "<label> CI lower" ...
template <class Result>
void expectStatisticPAndCi(const Result& ours, double statistic, const t::Reference& r, const std::string& stat,
                           const std::string& label, const std::string& prefix = "") {
    EXPECT_AGREES(statistic, t::at(r, prefix + stat), kEstimate, kEst, label + " " + stat);
    EXPECT_AGREES(ours.p, t::at(r, prefix + "p"), kP, kPv, label + " p");
    EXPECT_AGREES(ours.ciLower, t::at(r, prefix + "ci_lower"), kEstimate, kEst, label + " CI lower");
    EXPECT_AGREES(ours.ciUpper, t::at(r, prefix + "ci_upper"), kEstimate, kEst, label + " CI upper");
}

std::string ansurFile() { return t::sharedDataDir() + "/population/ANSUR_II_FEMALE_Public.csv"; }

} // namespace

TEST_F(AgainstScipy, Descriptives) {
    for (const auto& [name, x] : {std::pair{"rater1", rater1}, std::pair{"scan", scan}}) {
        const Descriptives d = describe(x);
        const auto r = call("describe", name);
        EXPECT_AGREES(d.mean, t::at(r, "mean"), kEstimate, kEst, "mean");
        EXPECT_AGREES(d.sd, t::at(r, "sd"), kEstimate, kEst, "sd");
        EXPECT_AGREES(d.variance, t::at(r, "variance"), kEstimate, kEst, "variance");
        EXPECT_AGREES(d.standardError, t::at(r, "se"), kEstimate, kEst, "se");
        EXPECT_AGREES(d.min, t::at(r, "min"), kEstimate, kEst, "min");
        EXPECT_AGREES(d.max, t::at(r, "max"), kEstimate, kEst, "max");
        EXPECT_AGREES(d.median, t::at(r, "median"), kEstimate, kEst, "median");
        EXPECT_AGREES(d.q1, t::at(r, "q1"), kEstimate, kEst, "q1");
        EXPECT_AGREES(d.q3, t::at(r, "q3"), kEstimate, kEst, "q3");
        EXPECT_AGREES(d.skewness, t::at(r, "skewness"), kEstimate, kEst, "skewness");
        EXPECT_AGREES(d.excessKurtosis, t::at(r, "kurtosis"), kEstimate, kEst, "kurtosis");
    }
}

TEST_F(AgainstScipy, KolmogorovSmirnov) {
    // Estimated parameters: D and the (conservative) Kolmogorov p that kstest reports.
    const KolmogorovSmirnovResult ks = kolmogorovSmirnovNormality(scan);
    auto r = call("ks", "scan");
    EXPECT_AGREES(ks.d, t::at(r, "d"), kEstimate, kEst, "KS D");
    EXPECT_AGREES(ks.pKolmogorov, t::at(r, "p"), kP, kPv, "KS p");
    // Fully specified null: the exact p value.
    const KolmogorovSmirnovResult known = kolmogorovSmirnovNormal(rater1, 80.0, 10.0);
    r = call("ks_known", "rater1 80 10");
    EXPECT_AGREES(known.d, t::at(r, "d"), kEstimate, kEst, "KS D (known)");
    EXPECT_AGREES(known.pKolmogorov, t::at(r, "p"), kP, kPv, "KS p (known)");
}

TEST_F(AgainstScipy, PearsonAndSpearman) {
    const Correlation p = pearson(scan, tape);
    expectStatisticPAndCi(p, p.r, call("pearson", "scan tape"), "r", "Pearson");
    const Correlation s = spearman(rater1, rater2); // tape rounding gives ties
    expectStatisticPAndCi(s, s.r, call("spearman", "rater1 rater2"), "rho", "Spearman");
}

TEST_F(AgainstScipy, TTests) {
    const TTest paired = pairedTTest(scan, tape);
    expectStatisticPAndCi(paired, paired.t, call("ttest_rel", "scan tape"), "t", "paired");
    // Unpaired: two groups of different size and spread (NA pads the shorter column).
    const Sample women = t::normalSample(30, 78.0, 9.0, 11u);
    Sample men = Sample::Constant(30, std::nan(""));
    men.head(22) = t::normalSample(22, 88.0, 13.0, 12u);
    const std::string groups = t::writeCsv("groups.csv", {"women", "men"}, {women, men});
    const auto r = t::scipy(python, "ttest_ind " + groups + " women men");
    const TTest student = studentTTest(women, men.head(22));
    const TTest welch = welchTTest(women, men.head(22));
    for (const auto& [name, test] : {std::pair{"student", student}, std::pair{"welch", welch}}) {
        const std::string n = name;
        expectStatisticPAndCi(test, test.t, r, "t", n, n + "_");
        EXPECT_AGREES(test.df, t::at(r, n + "_df"), kEstimate, kEst, n + " df");
    }
}

TEST_F(AgainstScipy, BlandAltmanAndIso20685) {
    const BlandAltman ba = blandAltman(scan, tape);
    const auto r = call("bland_altman", "scan tape");
    EXPECT_AGREES(ba.bias.value, t::at(r, "bias"), kEstimate, kEst, "bias");
    EXPECT_AGREES(ba.sdDifference, t::at(r, "sd"), kEstimate, kEst, "SD of differences");
    EXPECT_AGREES(ba.bias.lower, t::at(r, "bias_ci_lower"), kEstimate, kEst, "bias CI lower");
    EXPECT_AGREES(ba.bias.upper, t::at(r, "bias_ci_upper"), kEstimate, kEst, "bias CI upper");
    EXPECT_AGREES(ba.lowerLimit.value, t::at(r, "lower"), kEstimate, kEst, "lower LoA");
    EXPECT_AGREES(ba.lowerLimit.lower, t::at(r, "lower_ci_lower"), kEstimate, kEst, "lower LoA CI lower");
    EXPECT_AGREES(ba.lowerLimit.upper, t::at(r, "lower_ci_upper"), kEstimate, kEst, "lower LoA CI upper");
    EXPECT_AGREES(ba.upperLimit.value, t::at(r, "upper"), kEstimate, kEst, "upper LoA");
    EXPECT_AGREES(ba.upperLimit.lower, t::at(r, "upper_ci_lower"), kEstimate, kEst, "upper LoA CI lower");
    EXPECT_AGREES(ba.upperLimit.upper, t::at(r, "upper_ci_upper"), kEstimate, kEst, "upper LoA CI upper");
    EXPECT_AGREES(ba.proportionalBiasSlope, t::at(r, "slope"), kEstimate, kEst, "proportional bias slope");
    EXPECT_AGREES(ba.proportionalBiasP, t::at(r, "slope_p"), kP, kPv, "proportional bias p");

    // ISO 20685-1: the CI of the mean difference against the allowable error, both ways.
    const auto rel = call("ttest_rel", "scan tape");
    const double lo = t::at(rel, "ci_lower"), hi = t::at(rel, "ci_upper");
    const double bound = std::max(std::fabs(lo), std::fabs(hi));
    const Iso20685Check pass = iso20685Check(scan, tape, bound * 1.01);
    const Iso20685Check fail = iso20685Check(scan, tape, bound * 0.99);
    EXPECT_AGREES(pass.ciLower, lo, kEstimate, kEst, "ISO CI lower");
    EXPECT_AGREES(pass.ciUpper, hi, kEstimate, kEst, "ISO CI upper");
    EXPECT_TRUE(pass.withinAllowableError);
    EXPECT_FALSE(fail.withinAllowableError);
}

TEST_F(AgainstScipy, SimpleRegressionAndCorrelationMatrixOnAnsur) {
    if (!std::filesystem::exists(ansurFile())) GTEST_SKIP() << "ANSUR II file not found at " << ansurFile();
    const std::vector<std::string> cols = {"waistcircumference", "weightkg", "stature", "buttockcircumference",
                                           "chestcircumference"};
    CsvOptions options;
    options.subjectColumn = "SubjectId";
    options.columns = cols;
    const WideTable ansur = readWideCsv(ansurFile(), options);
    ASSERT_GT(ansur.subjects.size(), 1000U);
    const std::string csvPath = t::writeCsv("ansur.csv", cols,
                                            {ansur.column(cols[0]), ansur.column(cols[1]), ansur.column(cols[2]),
                                             ansur.column(cols[3]), ansur.column(cols[4])});

    const LinearRegression fit =
        simpleRegression(ansur.column("waistcircumference"), ansur.column("weightkg"), "waist");
    auto r = t::scipy(python, "linregress " + csvPath + " waistcircumference weightkg");
    EXPECT_AGREES(fit.coefficients[1].estimate, t::at(r, "slope"), kEstimate, kEst, "slope");
    EXPECT_AGREES(fit.coefficients[0].estimate, t::at(r, "intercept"), kEstimate, kEst, "intercept");
    EXPECT_AGREES(fit.coefficients[1].standardError, t::at(r, "slope_se"), kEstimate, kEst, "slope SE");
    EXPECT_AGREES(fit.coefficients[0].standardError, t::at(r, "intercept_se"), kEstimate, kEst, "intercept SE");
    EXPECT_AGREES(std::sqrt(fit.rSquared), t::at(r, "r"), kEstimate, kEst, "regression r");
    EXPECT_AGREES(fit.coefficients[1].p, t::at(r, "p"), kP, kPv, "slope p");

    // A 30-subject regression too, where p is not vanishingly small.
    const LinearRegression small = simpleRegression(scan, tape, "scan");
    r = call("linregress", "scan tape");
    EXPECT_AGREES(small.coefficients[1].estimate, t::at(r, "slope"), kEstimate, kEst, "slope (30)");
    EXPECT_AGREES(small.coefficients[1].p, t::at(r, "p"), kP, kPv, "slope p (30)");

    std::string args = "corrmatrix " + csvPath;
    for (const auto& c : cols) args += " " + c;
    r = t::scipy(python, args);
    const CorrelationMatrix m = correlationMatrix(ansur.values, ansur.columns);
    for (int i = 0; i < 5; ++i)
        for (int j = i + 1; j < 5; ++j) {
            const std::string k = std::to_string(i) + "_" + std::to_string(j);
            EXPECT_AGREES(m.r(i, j), t::at(r, "r_" + k), kEstimate, kEst, "matrix r " + k);
            EXPECT_AGREES(m.p(i, j), t::at(r, "p_" + k), kP, kPv, "matrix p " + k);
            EXPECT_EQ(m.n(i, j), static_cast<int>(t::at(r, "n_" + k)));
        }
}
