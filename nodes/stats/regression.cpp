#include "nodes/stats/regression.h"

#include "nodes/stats/distributions.h"

#include <Eigen/QR>

#include <cmath>

namespace soma::stats {

namespace {

void checkDesign(const Sample& y, const Eigen::MatrixXd& x, const std::vector<std::string>& names) {
    const std::string what = "linear regression";
    if (x.rows() != y.size())
        throw StatsError(what + ": mismatched lengths (" + std::to_string(y.size()) + " responses, " +
                         std::to_string(x.rows()) + " predictor rows)");
    if (static_cast<std::size_t>(x.cols()) != names.size())
        throw StatsError(what + ": " + std::to_string(names.size()) + " names for " + std::to_string(x.cols()) +
                         " predictors");
    if (x.cols() < 1) throw StatsError(what + ": needs at least one predictor");
    const auto needed = std::max<std::size_t>(3, static_cast<std::size_t>(x.cols()) + 2);
    requireSubjects(static_cast<std::size_t>(y.size()), needed, what);
    requireFinite(y, what);
    if (!x.allFinite()) throw StatsError(what + ": non-finite predictor value");
    requireVariance(y, what, "the response");
    for (Eigen::Index j = 0; j < x.cols(); ++j) requireVariance(x.col(j), what, names[j]);
}

// (X'X)^{-1} from the pivoted QR factors: X P = Q R, so (X'X)^{-1} = P R^{-1} R^{-T} P'.
Eigen::MatrixXd unscaledCovariance(const Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr) {
    const auto p = qr.cols();
    const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
    const Eigen::MatrixXd rInverse = r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
    const Eigen::MatrixXd pivoted = rInverse * rInverse.transpose();
    return qr.colsPermutation() * pivoted * qr.colsPermutation().transpose();
}

} // namespace

LinearRegression linearRegression(const Sample& y, const Eigen::MatrixXd& predictors,
                                  const std::vector<std::string>& names, double confidence) {
    checkDesign(y, predictors, names);
    if (!(confidence > 0.0 && confidence < 1.0))
        throw StatsError("linear regression: confidence level must lie in (0, 1)");
    const auto n = y.size();
    const auto p = predictors.cols();
    Eigen::MatrixXd design(n, p + 1);
    design.col(0).setOnes();
    design.rightCols(p) = predictors;

    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
    if (qr.rank() < design.cols())
        throw StatsError("linear regression: predictors are collinear (design rank " + std::to_string(qr.rank()) +
                         " < " + std::to_string(design.cols()) + ")");
    const Eigen::VectorXd beta = qr.solve(y);

    LinearRegression r;
    r.n = static_cast<std::size_t>(n);
    r.predictors = static_cast<std::size_t>(p);
    r.confidence = confidence;
    r.fitted = design * beta;
    r.residuals = y - r.fitted;
    const double sse = r.residuals.squaredNorm();
    const double sst = (y.array() - y.mean()).square().sum();
    const double dfResidual = static_cast<double>(n - p - 1);
    r.rSquared = 1.0 - sse / sst;
    r.adjustedRSquared = 1.0 - (1.0 - r.rSquared) * (static_cast<double>(n) - 1.0) / dfResidual;
    const double sigma2 = sse / dfResidual;
    r.residualStandardError = std::sqrt(sigma2);
    r.fDf1 = static_cast<double>(p);
    r.fDf2 = dfResidual;
    r.fStatistic = ((sst - sse) / r.fDf1) / sigma2;
    r.fP = fisherFSf(r.fStatistic, r.fDf1, r.fDf2);

    const Eigen::MatrixXd cov = unscaledCovariance(qr) * sigma2;
    const double tCrit = studentTQuantile(0.5 + confidence / 2.0, dfResidual);
    for (Eigen::Index j = 0; j <= p; ++j) {
        RegressionCoefficient c;
        c.name = j == 0 ? "(Intercept)" : names[static_cast<std::size_t>(j - 1)];
        c.estimate = beta(j);
        c.standardError = std::sqrt(cov(j, j));
        c.t = c.estimate / c.standardError;
        c.p = studentTTwoSidedP(c.t, dfResidual);
        c.ciLower = c.estimate - tCrit * c.standardError;
        c.ciUpper = c.estimate + tCrit * c.standardError;
        r.coefficients.push_back(c);
    }
    return r;
}

LinearRegression simpleRegression(const Sample& x, const Sample& y, const std::string& xName, double confidence) {
    requireSameLength(x, y, "simple linear regression");
    return linearRegression(y, Eigen::MatrixXd(x), {xName}, confidence);
}

} // namespace soma::stats
