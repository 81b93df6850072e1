#pragma once
/// \file ttest.h
/// \brief Two-tailed t tests: paired, unpaired with pooled variance (Student) and unpaired
/// with separate variances (Welch-Satterthwaite).

#include "nodes/stats/descriptive.h"

namespace soma::stats {

struct TTest {
    std::size_t n1 = 0, n2 = 0; ///< n2 == n1 for the paired test
    double meanDifference = 0;  ///< mean(a) - mean(b)
    double standardError = 0;
    double t = 0, df = 0;
    double p = 0;                    ///< two-tailed
    double ciLower = 0, ciUpper = 0; ///< CI of the mean difference
    double confidence = 0.95;
};

/// \brief Paired t test on a - b (method A minus method B on the same subjects).
/// \param a          method A, one value per subject
/// \param b          method B, same subjects
/// \param confidence the CI level, in (0, 1)
/// \throw StatsError for mismatched lengths, fewer than 3 subjects, a non-finite value, a level
///        outside (0, 1), or differences that are all equal
TTest pairedTTest(const Sample& a, const Sample& b, double confidence = 0.95);
/// \brief Unpaired t test assuming equal variances.
/// \param a          the first group
/// \param b          the second group
/// \param confidence the CI level, in (0, 1)
/// \throw StatsError for a group of fewer than 3, a non-finite value, a level outside (0, 1), or
///        zero variance in both groups
TTest studentTTest(const Sample& a, const Sample& b, double confidence = 0.95);
/// \brief Unpaired t test without assuming equal variances; df by Welch-Satterthwaite.
/// \param a          the first group
/// \param b          the second group
/// \param confidence the CI level, in (0, 1)
/// \throw StatsError as studentTTest
TTest welchTTest(const Sample& a, const Sample& b, double confidence = 0.95);
/// \brief One-sample t test of mean(x) = mu0; meanDifference is mean(x) - mu0.
/// \param x          the sample
/// \param mu0        the mean under the null
/// \param confidence the CI level, in (0, 1)
/// \throw StatsError for fewer than 3 values, a non-finite one, a level outside (0, 1), or values
///        all equal
TTest oneSampleTTest(const Sample& x, double mu0, double confidence = 0.95);

} // namespace soma::stats
