// ICC, Cronbach's alpha, multiple regression and the Lilliefors test against R: psych::ICC,
// psych::alpha, lm() and nortest::lillie.test, run on the same data.
#include "nodes/stats/icc.h"
#include "nodes/stats/normality.h"
#include "nodes/stats/regression.h"
#include "nodes/stats/table.h"

#include "tests/nodes/stats/support.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace soma::stats;
namespace t = soma::stats::test;

namespace {

constexpr double kEstimate = 1e-6;
constexpr double kP = 1e-4;

std::vector<Sample> columnsOf(const Eigen::MatrixXd& m) {
    std::vector<Sample> cols;
    for (Eigen::Index j = 0; j < m.cols(); ++j) cols.push_back(m.col(j));
    return cols;
}

std::string ansurFile() { return t::sharedDataDir() + "/population/ANSUR_II_FEMALE_Public.csv"; }

} // namespace

TEST(AgainstR, IccAllSixFormsOnWaistGirths) {
    const auto rscript = t::rscriptWithPsych();
    if (!rscript) GTEST_SKIP() << "Rscript with psych not found (apt-get install r-base-core r-cran-psych)";
    for (unsigned seed : {3u, 20240917u}) {
        const Eigen::MatrixXd waist = t::waistGirths(30, 3, seed);
        const IccResult icc = intraclassCorrelation(waist);
        const auto ref = t::rPsych(*rscript, "icc " + t::writeCsv("icc.csv", {"r1", "r2", "r3"}, columnsOf(waist)));
        for (const IccEstimate& e : icc.estimates) {
            const std::string k = e.psychName;
            EXPECT_AGREES(e.value, t::at(ref, k + "_icc"), kEstimate, "ICC estimate vs R psych", k);
            EXPECT_AGREES(e.f, t::at(ref, k + "_F"), kEstimate, "ICC estimate vs R psych", k + " F");
            EXPECT_AGREES(e.df1, t::at(ref, k + "_df1"), kEstimate, "ICC estimate vs R psych", k + " df1");
            EXPECT_AGREES(e.df2, t::at(ref, k + "_df2"), kEstimate, "ICC estimate vs R psych", k + " df2");
            EXPECT_AGREES(e.p, t::at(ref, k + "_p"), kP, "ICC p vs R psych", k + " p");
            EXPECT_AGREES(e.lower, t::at(ref, k + "_lower"), kEstimate, "ICC CI vs R psych", k + " lower");
            EXPECT_AGREES(e.upper, t::at(ref, k + "_upper"), kEstimate, "ICC CI vs R psych", k + " upper");
        }
    }
}

TEST(AgainstR, CronbachAlpha) {
    const auto rscript = t::rscriptWithPsych();
    if (!rscript) GTEST_SKIP() << "Rscript with psych not found (apt-get install r-base-core r-cran-psych)";
    const Eigen::MatrixXd trials = t::waistGirths(30, 4, 99u);
    const CronbachAlpha a = cronbachAlpha(trials);
    const auto ref =
        t::rPsych(*rscript, "alpha " + t::writeCsv("alpha.csv", {"t1", "t2", "t3", "t4"}, columnsOf(trials)));
    EXPECT_AGREES(a.alpha, t::at(ref, "raw_alpha"), kEstimate, "alpha vs R psych", "raw alpha");
    EXPECT_AGREES(a.standardizedAlpha, t::at(ref, "std_alpha"), kEstimate, "alpha vs R psych", "standardized alpha");
    EXPECT_AGREES(a.meanInterItemR, t::at(ref, "average_r"), kEstimate, "alpha vs R psych", "average r");
}

TEST(AgainstR, MultipleRegressionOnAnsur) {
    const auto rscript = t::rscriptWithPsych();
    if (!rscript) GTEST_SKIP() << "Rscript with psych not found (apt-get install r-base-core r-cran-psych)";
    if (!std::filesystem::exists(ansurFile())) GTEST_SKIP() << "ANSUR II file not found at " << ansurFile();
    const std::vector<std::string> cols = {"weightkg", "waistcircumference", "stature", "hipbreadth"};
    CsvOptions options;
    options.subjectColumn = "SubjectId";
    options.columns = cols;
    const WideTable ansur = readWideCsv(ansurFile(), options);
    // The first 60 women: a lab-sized study, where p values are not all underflowed.
    const Eigen::MatrixXd study = ansur.values.topRows(60);
    const LinearRegression fit = linearRegression(study.col(0), study.rightCols(3), {cols[1], cols[2], cols[3]});
    const auto ref = t::rPsych(*rscript, "lm " + t::writeCsv("lm.csv", cols, columnsOf(study)) +
                                             " weightkg waistcircumference stature hipbreadth");
    for (std::size_t j = 0; j < fit.coefficients.size(); ++j) {
        const std::string k = std::to_string(j);
        const RegressionCoefficient& c = fit.coefficients[j];
        EXPECT_AGREES(c.estimate, t::at(ref, "estimate_" + k), kEstimate, "regression vs R lm", c.name);
        EXPECT_AGREES(c.standardError, t::at(ref, "se_" + k), kEstimate, "regression vs R lm", c.name + " SE");
        EXPECT_AGREES(c.t, t::at(ref, "t_" + k), kEstimate, "regression vs R lm", c.name + " t");
        EXPECT_AGREES(c.p, t::at(ref, "p_" + k), kP, "regression p vs R lm", c.name + " p");
        EXPECT_AGREES(c.ciLower, t::at(ref, "ci_lower_" + k), kEstimate, "regression vs R lm", c.name + " CI lower");
        EXPECT_AGREES(c.ciUpper, t::at(ref, "ci_upper_" + k), kEstimate, "regression vs R lm", c.name + " CI upper");
    }
    EXPECT_AGREES(fit.rSquared, t::at(ref, "r_squared"), kEstimate, "regression vs R lm", "R^2");
    EXPECT_AGREES(fit.adjustedRSquared, t::at(ref, "adj_r_squared"), kEstimate, "regression vs R lm", "adjusted R^2");
    EXPECT_AGREES(fit.residualStandardError, t::at(ref, "sigma"), kEstimate, "regression vs R lm", "sigma");
    EXPECT_AGREES(fit.fStatistic, t::at(ref, "F"), kEstimate, "regression vs R lm", "F");
    EXPECT_AGREES(fit.fDf2, t::at(ref, "df2"), kEstimate, "regression vs R lm", "F df2");
    EXPECT_AGREES(fit.fP, t::at(ref, "F_p"), kP, "regression p vs R lm", "F p");
}

TEST(AgainstR, LillieforsMatchesNortest) {
    const auto rscript = t::rscriptWithPsych(true);
    if (!rscript)
        GTEST_SKIP() << "Rscript with psych and nortest not found (apt-get install r-cran-psych r-cran-nortest)";
    // n = 30 (Dallal-Wilkinson branch or Stephens' branch, whichever the data fall in), a
    // skewed sample that rejects, and n > 100 (the D-W rescaling).
    Sample skewed = t::normalSample(40, 0.0, 1.0, 5u);
    skewed = skewed.array().exp();
    const Sample ordinary = t::waistGirths(30, 1, 17u).col(0);
    const Sample large = t::normalSample(400, 1650.0, 65.0, 8u);
    Sample pad = Sample::Constant(400, std::nan(""));
    Sample a = pad, b = pad;
    a.head(40) = skewed;
    b.head(30) = ordinary;
    const std::string csv = t::writeCsv("lillie.csv", {"skewed", "ordinary", "large"}, {a, b, large});
    for (const auto& [name, x] :
         {std::pair{"skewed", skewed}, std::pair{"ordinary", ordinary}, std::pair{"large", large}}) {
        const KolmogorovSmirnovResult ks = kolmogorovSmirnovNormality(x);
        const auto ref = t::rPsych(*rscript, std::string("lillie ") + csv + " " + name);
        EXPECT_AGREES(ks.d, t::at(ref, "d"), kEstimate, "Lilliefors D vs R nortest", name);
        EXPECT_AGREES(ks.pLilliefors, t::at(ref, "p"), kP, "Lilliefors p vs R nortest", name);
    }
}
