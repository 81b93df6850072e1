#include "nodes/stats/icc.h"

#include "nodes/stats/descriptive.h"
#include "nodes/stats/distributions.h"

#include <cmath>

namespace soma::stats {

namespace {

void checkRatings(const Eigen::MatrixXd& x, const std::string& what, const char* columns) {
    requireSubjects(static_cast<std::size_t>(x.rows()), 3, what);
    if (x.cols() < 2) throw StatsError(what + ": needs at least 2 " + columns + ", got " + std::to_string(x.cols()));
    if (!x.allFinite()) throw StatsError(what + ": missing or non-finite value (use listwise deletion first)");
}

IccAnova twoWayAnova(const Eigen::MatrixXd& x) {
    IccAnova a;
    a.subjects = static_cast<std::size_t>(x.rows());
    a.raters = static_cast<std::size_t>(x.cols());
    const double n = static_cast<double>(a.subjects), k = static_cast<double>(a.raters);
    const double grand = x.mean();
    const double ssTotal = (x.array() - grand).square().sum();
    const double ssSubjects = k * (x.rowwise().mean().array() - grand).square().sum();
    const double ssRaters = n * (x.colwise().mean().array() - grand).square().sum();
    const double ssResidual = std::max(0.0, ssTotal - ssSubjects - ssRaters);
    a.msBetweenSubjects = ssSubjects / (n - 1.0);
    a.msWithinSubjects = (ssTotal - ssSubjects) / (n * (k - 1.0));
    a.msBetweenRaters = ssRaters / (k - 1.0);
    a.msResidual = ssResidual / ((n - 1.0) * (k - 1.0));
    return a;
}

IccEstimate named(IccForm form, const char* sf, const char* mw, const char* psych, const char* model, double value) {
    IccEstimate e;
    e.form = form;
    e.shroutFleissName = sf;
    e.mcGrawWongName = mw;
    e.psychName = psych;
    e.model = model;
    e.value = value;
    return e;
}

void setFTest(IccEstimate& e, double f, double df1, double df2) {
    e.f = f;
    e.df1 = df1;
    e.df2 = df2;
    e.p = fisherFSf(f, df1, df2);
}

// Confidence limits of a single-rater form and its mean of k from the limits of its F test:
// F_L = F / F_{tail}(df1, df2), F_U = F * F_{tail}(df2, df1) (Shrout & Fleiss 1979).
void fLimits(IccEstimate& single, IccEstimate& average, double f, double tail, double df1, double df2, double k) {
    const double fL = f / fisherFQuantile(tail, df1, df2);
    const double fU = f * fisherFQuantile(tail, df2, df1);
    single.lower = (fL - 1.0) / (fL + k - 1.0);
    single.upper = (fU - 1.0) / (fU + k - 1.0);
    average.lower = 1.0 - 1.0 / fL;
    average.upper = 1.0 - 1.0 / fU;
}

// Confidence limits of ICC(2,1) (absolute agreement): Satterthwaite's df for the linear
// combination of mean squares (Shrout & Fleiss 1979 eq. 7; McGraw & Wong 1996 Table 7).
void absoluteAgreementLimits(const IccAnova& a, double icc2, double tail, IccEstimate& single, IccEstimate& average) {
    const double n = static_cast<double>(a.subjects), k = static_cast<double>(a.raters);
    const double bms = a.msBetweenSubjects, jms = a.msBetweenRaters, ems = a.msResidual;
    const double fj = jms / ems;
    const double common = n * (1.0 + (k - 1.0) * icc2) - k * icc2;
    const double vn = (k - 1.0) * (n - 1.0) * std::pow(k * icc2 * fj + common, 2);
    const double vd = (n - 1.0) * k * k * icc2 * icc2 * fj * fj + common * common;
    const double v = vn / vd;
    const double fUpper = fisherFQuantile(tail, n - 1.0, v);
    const double fLower = fisherFQuantile(tail, v, n - 1.0);
    const double raterTerm = k * jms + (k * n - k - n) * ems;
    single.lower = n * (bms - fUpper * ems) / (fUpper * raterTerm + n * bms);
    single.upper = n * (fLower * bms - ems) / (raterTerm + n * fLower * bms);
    // Spearman-Brown step-up of the single-rater limits gives the k-rater limits.
    auto stepUp = [k](double r) { return k * r / (1.0 + (k - 1.0) * r); };
    average.lower = stepUp(single.lower);
    average.upper = stepUp(single.upper);
}

} // namespace

IccResult intraclassCorrelation(const Eigen::MatrixXd& ratings, double confidence) {
    const std::string what = "intraclass correlation";
    checkRatings(ratings, what, "raters");
    if (!(confidence > 0.0 && confidence < 1.0)) throw StatsError(what + ": confidence level must lie in (0, 1)");
    IccResult r;
    r.confidence = confidence;
    r.anova = twoWayAnova(ratings);
    const IccAnova& a = r.anova;
    const double n = static_cast<double>(a.subjects), k = static_cast<double>(a.raters);
    const double bms = a.msBetweenSubjects, wms = a.msWithinSubjects;
    const double jms = a.msBetweenRaters, ems = a.msResidual;
    if (bms == 0.0) throw StatsError(what + ": zero variance between subjects");
    if (wms == 0.0 || ems == 0.0) throw StatsError(what + ": zero residual variance (all raters agree exactly)");

    // Shrout & Fleiss (1979), Table 2 / equations 2-4 and their k-rater forms.
    r.estimates = {
        named(IccForm::Icc1_1, "ICC(1,1)", "ICC(1)", "ICC1", "one-way random, single rater",
              (bms - wms) / (bms + (k - 1.0) * wms)),
        named(IccForm::Icc2_1, "ICC(2,1)", "ICC(A,1)", "ICC2", "two-way random, absolute agreement, single rater",
              (bms - ems) / (bms + (k - 1.0) * ems + k * (jms - ems) / n)),
        named(IccForm::Icc3_1, "ICC(3,1)", "ICC(C,1)", "ICC3", "two-way mixed, consistency, single rater",
              (bms - ems) / (bms + (k - 1.0) * ems)),
        named(IccForm::Icc1_k, "ICC(1,k)", "ICC(k)", "ICC1k", "one-way random, mean of k raters", (bms - wms) / bms),
        named(IccForm::Icc2_k, "ICC(2,k)", "ICC(A,k)", "ICC2k", "two-way random, absolute agreement, mean of k raters",
              (bms - ems) / (bms + (jms - ems) / n)),
        named(IccForm::Icc3_k, "ICC(3,k)", "ICC(C,k)", "ICC3k", "two-way mixed, consistency, mean of k raters",
              (bms - ems) / bms),
    };

    const double dfSubjects = n - 1.0, dfWithin = n * (k - 1.0);
    const double dfResidual = (n - 1.0) * (k - 1.0);
    const double fOneWay = bms / wms, fTwoWay = bms / ems;
    auto& e = r.estimates;
    // psych::ICC tests every two-way form with BMS/EMS, including absolute agreement.
    setFTest(e[0], fOneWay, dfSubjects, dfWithin);
    setFTest(e[3], fOneWay, dfSubjects, dfWithin);
    for (std::size_t i : {1, 2, 4, 5}) setFTest(e[i], fTwoWay, dfSubjects, dfResidual);

    const double tail = 1.0 - (1.0 - confidence) / 2.0;
    // One-way: F_L = F / F_{tail}(n-1, n(k-1)), F_U = F * F_{tail}(n(k-1), n-1).
    fLimits(e[0], e[3], fOneWay, tail, dfSubjects, dfWithin, k);
    // Consistency: the same with the two-way residual.
    fLimits(e[2], e[5], fTwoWay, tail, dfSubjects, dfResidual, k);
    absoluteAgreementLimits(a, e[1].value, tail, e[1], e[4]);
    return r;
}

CronbachAlpha cronbachAlpha(const Eigen::MatrixXd& items) {
    const std::string what = "Cronbach's alpha";
    checkRatings(items, what, "items");
    CronbachAlpha c;
    c.subjects = static_cast<std::size_t>(items.rows());
    c.items = static_cast<std::size_t>(items.cols());
    const double k = static_cast<double>(c.items);
    const Eigen::MatrixXd centred = items.rowwise() - items.colwise().mean();
    const Eigen::MatrixXd cov = centred.transpose() * centred / (static_cast<double>(items.rows()) - 1.0);
    const Eigen::VectorXd var = cov.diagonal();
    for (Eigen::Index j = 0; j < var.size(); ++j)
        if (var(j) == 0.0) throw StatsError(what + ": zero variance in item " + std::to_string(j + 1));
    const double totalVariance = cov.sum(); // var(row sums) = sum of all covariances
    c.alpha = k / (k - 1.0) * (1.0 - var.sum() / totalVariance);
    const Eigen::VectorXd inverseSd = var.cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd corr = inverseSd.asDiagonal() * cov * inverseSd.asDiagonal();
    c.meanInterItemR = (corr.sum() - k) / (k * (k - 1.0));
    c.standardizedAlpha = k * c.meanInterItemR / (1.0 + (k - 1.0) * c.meanInterItemR);
    return c;
}

} // namespace soma::stats
