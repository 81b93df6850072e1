#pragma once
/// \file regression.h
/// \brief Ordinary least-squares linear regression with an intercept.

#include "nodes/stats/descriptive.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace soma::stats {

struct RegressionCoefficient {
    std::string name; ///< "(Intercept)" or the predictor's name
    double estimate = 0, standardError = 0, t = 0, p = 0;
    double ciLower = 0, ciUpper = 0;
};

struct LinearRegression {
    std::size_t n = 0, predictors = 0;
    std::vector<RegressionCoefficient> coefficients; ///< intercept first
    double rSquared = 0, adjustedRSquared = 0;
    double residualStandardError = 0;                  ///< sqrt(SSE / (n - p - 1))
    double fStatistic = 0, fDf1 = 0, fDf2 = 0, fP = 0; ///< overall F test
    double confidence = 0.95;
    Sample fitted, residuals;
};

/// \brief y = b0 + X b + e by a column-pivoted Householder QR of [1 X] (no normal equations, so
/// raw millimetre-scale predictors lose no precision). Throws StatsError for mismatched
/// lengths, n < max(3, p + 2), non-finite values, zero variance in y, or collinear predictors.
/// \param y          the response, one value per subject
/// \param predictors subjects x p, p >= 1
/// \param names      one per predictor column
/// \param confidence the coefficients' CI level, in (0, 1)
/// \throw StatsError as said; also for a name count other than p, no predictor, a predictor
///        whose values are all equal, or a level outside (0, 1)
LinearRegression linearRegression(const Sample& y, const Eigen::MatrixXd& predictors,
                                  const std::vector<std::string>& names, double confidence = 0.95);

/// \brief y = a + b x.
/// \param x          the predictor, one value per subject
/// \param y          the response, same subjects
/// \param xName      the slope's coefficient name
/// \param confidence the CI level, in (0, 1)
/// \throw StatsError as linearRegression
LinearRegression simpleRegression(const Sample& x, const Sample& y, const std::string& xName = "x",
                                  double confidence = 0.95);

} // namespace soma::stats
