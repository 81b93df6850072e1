#pragma once
/// \file agreement.h
/// \brief Agreement of two measurement methods on the same subjects: Bland-Altman analysis
/// and the ISO 20685-1 acceptance check for 3D-scan-derived body dimensions.

#include "nodes/stats/descriptive.h"
#include "nodes/stats/regression.h"

namespace soma::stats {

/// An estimate with its confidence interval.
struct Interval {
    double value = 0, lower = 0, upper = 0;
};

struct BlandAltman {
    std::size_t n = 0;
    double confidence = 0.95; ///< level of the CIs
    double coverage = 0.95;   ///< share of differences the limits should contain
    double multiplier = 0;    ///< z_{(1+coverage)/2}, 1.96 for 95 %
    Interval bias;            ///< mean difference a - b, t-based CI
    double sdDifference = 0;
    Interval lowerLimit, upperLimit; ///< limits of agreement with their CIs
    /// Difference regressed on the mean: a slope far from 0 is proportional bias
    /// (Bland & Altman 1999, section 3.2).
    double proportionalBiasSlope = 0, proportionalBiasP = 0;
    Sample means, differences; ///< per subject, for the plot
};

/// \brief Bland & Altman (1999, Stat. Methods Med. Res. 8:135), section 2.1-2.2: bias d, SD s,
/// limits d -/+ z s; CI of the bias d -/+ t_{n-1} s / sqrt(n); CI of each limit
/// +/- t_{n-1} SE with SE = s sqrt(1/n + z^2 / (2 (n - 1))) (the approximate variance of
/// d + z s; B&A round it to sqrt(3 s^2 / n)). Differences are a - b.
/// \param a          the first method's values, one per subject
/// \param b          the second method's, same subjects in the same order
/// \param confidence the level of the CIs, in (0, 1)
/// \param coverage   the share of differences the limits should hold, in (0, 1)
/// \throw StatsError for mismatched lengths, fewer than 3 subjects, a non-finite value, a level
///        outside (0, 1), or differences that are all equal (the proportional-bias fit, where
///        undefined, gives NaN instead)
BlandAltman blandAltman(const Sample& a, const Sample& b, double confidence = 0.95, double coverage = 0.95);

/// ISO 20685-1:2018 validation: the 1 - alpha confidence interval of the mean difference
/// between the scan-derived and the traditional measurement must lie inside
/// [-allowableError, +allowableError] (the standard's "maximum allowable error").
struct Iso20685Check {
    std::size_t n = 0;
    double meanDifference = 0, ciLower = 0, ciUpper = 0;
    double allowableError = 0;
    double confidence = 0.95;
    bool withinAllowableError = false;
};

/// \brief The ISO 20685-1 check of a scan method against a reference, by the paired t interval.
/// \param scan           scan-derived values, one per subject
/// \param reference      the traditional values, same subjects
/// \param allowableError the maximum allowable error, in the values' unit, > 0
/// \param confidence     1 - alpha, in (0, 1)
/// \throw StatsError for an allowable error not positive, or as pairedTTest
Iso20685Check iso20685Check(const Sample& scan, const Sample& reference, double allowableError,
                            double confidence = 0.95);

} // namespace soma::stats
