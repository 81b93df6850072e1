// The data problems a lab will hit: too few subjects, zero variance, mismatched lengths.
#include "nodes/stats/agreement.h"
#include "nodes/stats/correlation.h"
#include "nodes/stats/icc.h"
#include "nodes/stats/normality.h"
#include "nodes/stats/regression.h"
#include "nodes/stats/ttest.h"

#include <gtest/gtest.h>

using namespace soma::stats;

namespace {

template <class F>
std::string messageOf(F f) {
    try {
        f();
    } catch (const StatsError& e) {
        return e.what();
    }
    return "(no StatsError)";
}

Sample values(std::initializer_list<double> v) {
    Sample s(static_cast<Eigen::Index>(v.size()));
    Eigen::Index i = 0;
    for (double x : v) s(i++) = x;
    return s;
}

} // namespace

TEST(StatsErrors, FewerThanThreeSubjects) {
    const Sample two = values({80.1, 82.3});
    EXPECT_NE(messageOf([&] { pearson(two, two); }).find("needs at least 3 subjects, got 2"), std::string::npos);
    EXPECT_THROW(pairedTTest(two, two), StatsError);
    EXPECT_THROW(describe(two), StatsError);
    EXPECT_THROW(blandAltman(two, two), StatsError);
    EXPECT_THROW(intraclassCorrelation(Eigen::MatrixXd::Random(2, 3)), StatsError);
    EXPECT_THROW(kolmogorovSmirnovNormality(two), StatsError);
}

TEST(StatsErrors, ZeroVariance) {
    const Sample constant = values({80, 80, 80, 80});
    const Sample varied = values({79, 81, 80, 83});
    EXPECT_NE(messageOf([&] { pearson(constant, varied); }).find("zero variance"), std::string::npos);
    EXPECT_THROW(spearman(varied, constant), StatsError);
    EXPECT_THROW(pairedTTest(varied, varied), StatsError); // differences all zero
    EXPECT_THROW(kolmogorovSmirnovNormality(constant), StatsError);
    EXPECT_THROW(simpleRegression(constant, varied), StatsError);
    Eigen::MatrixXd same = Eigen::MatrixXd::Constant(5, 3, 70.0);
    EXPECT_THROW(intraclassCorrelation(same), StatsError);
    EXPECT_THROW(cronbachAlpha(same), StatsError);
}

TEST(StatsErrors, MismatchedLengths) {
    const Sample a = values({1, 2, 3, 4}), b = values({1, 2, 4});
    EXPECT_NE(messageOf([&] { pairedTTest(a, b); }).find("mismatched lengths (4 vs 3)"), std::string::npos);
    EXPECT_THROW(pearson(a, b), StatsError);
    EXPECT_THROW(blandAltman(a, b), StatsError);
    EXPECT_THROW(iso20685Check(a, b, 1.0), StatsError);
    EXPECT_THROW(linearRegression(a, Eigen::MatrixXd::Random(3, 1), {"x"}), StatsError);
}

TEST(StatsErrors, MissingValuesAndCollinearity) {
    Sample a = values({1, 2, 3, 4, 5});
    Sample b = a;
    b(2) = std::nan("");
    EXPECT_NE(messageOf([&] { pearson(a, b); }).find("non-finite"), std::string::npos);
    Eigen::MatrixXd x(6, 2);
    x << 1, 2, 2, 4, 3, 6, 4, 8, 5, 10, 6, 12;
    EXPECT_NE(messageOf([&] {
                  linearRegression(values({1, 3, 2, 5, 4, 6}), x, {"a", "b"});
              }).find("collinear"),
              std::string::npos);
}

TEST(StatsErrors, PerfectAgreementIsReportedNotDividedByZero) {
    Eigen::MatrixXd ratings(4, 2);
    ratings << 70, 70, 75, 75, 80, 80, 90, 90;
    EXPECT_NE(messageOf([&] { intraclassCorrelation(ratings); }).find("zero residual variance"), std::string::npos);
}
