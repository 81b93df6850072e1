#pragma once
/// \file ttest.h
/// \brief Two-tailed t tests: paired, unpaired with pooled variance (Student) and unpaired
/// with separate variances (Welch-Satterthwaite).

#include "nodes/stats/descriptive.h"

namespace soma::stats {

struct TTest {
    std::size_t n1 = 0, n2 = 0;     ///< n2 == n1 for the paired test
    double meanDifference = 0;      ///< mean(a) - mean(b)
    double standardError = 0;
    double t = 0, df = 0;
    double p = 0;                   ///< two-tailed
    double ciLower = 0, ciUpper = 0;  ///< CI of the mean difference
    double confidence = 0.95;
};

/// Paired t test on a - b (method A minus method B on the same subjects).
TTest pairedTTest(const Sample& a, const Sample& b, double confidence = 0.95);
/// Unpaired t test assuming equal variances.
TTest studentTTest(const Sample& a, const Sample& b, double confidence = 0.95);
/// Unpaired t test without assuming equal variances; df by Welch-Satterthwaite.
TTest welchTTest(const Sample& a, const Sample& b, double confidence = 0.95);
/// One-sample t test of mean(x) = mu0; meanDifference is mean(x) - mu0.
TTest oneSampleTTest(const Sample& x, double mu0, double confidence = 0.95);

}  // namespace soma::stats
