#pragma once
/// \file correlation.h
/// \brief Pearson and Spearman correlation with p values and Fisher-z intervals, and the
/// correlation matrix of several measurements (the thesis's Table 2).

#include "nodes/stats/descriptive.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace soma::stats {

struct Correlation {
    std::size_t n = 0;
    double r = 0;
    double t = 0;                    ///< r sqrt(n-2) / sqrt(1-r^2)
    double df = 0;                   ///< n - 2
    double p = 0;                    ///< two-sided, from Student t with n - 2 df
    double ciLower = 0, ciUpper = 0; ///< Fisher-z interval; NaN when n <= 3
    double confidence = 0.95;
};

/// \brief Pearson's r. The p value is the exact one under bivariate normality (t with n-2 df, the
/// same as SciPy's beta form); the CI is tanh(atanh r -/+ z_{(1+c)/2} / sqrt(n-3)).
/// \param x          the first variable, one value per subject
/// \param y          the second, same subjects
/// \param confidence the CI's level, in (0, 1)
/// \throw StatsError for mismatched lengths, fewer than 3 subjects, a non-finite value, a
///        variable whose values are all equal, or a level outside (0, 1)
Correlation pearson(const Sample& x, const Sample& y, double confidence = 0.95);

/// \brief Spearman's rho: Pearson's r of average ranks. p from t with n-2 df (as SciPy and SPSS);
/// the Fisher-z CI uses the Fieller, Hartley & Pearson (1957) standard error
/// sqrt(1.06 / (n - 3)), since the plain 1/sqrt(n-3) is too narrow for ranks.
/// \param x          the first variable, one value per subject
/// \param y          the second, same subjects
/// \param confidence the CI's level, in (0, 1)
/// \throw StatsError as pearson
Correlation spearman(const Sample& x, const Sample& y, double confidence = 0.95);

enum class CorrelationMethod { Pearson, Spearman };

/// Pairwise correlations of the columns of `data` (subjects x measurements). NaN marks a
/// missing value; each pair uses the subjects present in both columns (pairwise deletion).
/// Use listwise deletion by removing incomplete rows first (table.h: listwiseComplete).
struct CorrelationMatrix {
    std::vector<std::string> names;
    Eigen::MatrixXd r, p, ciLower, ciUpper;
    Eigen::MatrixXi n;
    CorrelationMethod method = CorrelationMethod::Pearson;
};

/// \brief Pairwise correlations of the columns of `data` (see CorrelationMatrix); the diagonal is
/// r = 1, p = 0.
/// \param data       subjects x measurements; NaN: missing
/// \param names      one per column
/// \param method     Pearson or Spearman
/// \param confidence the CIs' level, in (0, 1)
/// \throw StatsError for a name count other than the column count, or as pearson for a pair
///        (naming both columns)
CorrelationMatrix correlationMatrix(const Eigen::MatrixXd& data, const std::vector<std::string>& names,
                                    CorrelationMethod method = CorrelationMethod::Pearson, double confidence = 0.95);

} // namespace soma::stats
