#include "nodes/stats/agreement.h"

#include "nodes/stats/distributions.h"
#include "nodes/stats/ttest.h"

#include <cmath>

namespace soma::stats {

namespace {

void checkLevel(double level, const std::string& what) {
    if (!(level > 0.0 && level < 1.0)) throw StatsError(what + ": level must lie in (0, 1)");
}

} // namespace

BlandAltman blandAltman(const Sample& a, const Sample& b, double confidence, double coverage) {
    const std::string what = "Bland-Altman analysis";
    requireSameLength(a, b, what);
    requireSubjects(static_cast<std::size_t>(a.size()), 3, what);
    requireFinite(a, what);
    requireFinite(b, what);
    checkLevel(confidence, what);
    checkLevel(coverage, what);
    BlandAltman ba;
    ba.n = static_cast<std::size_t>(a.size());
    ba.confidence = confidence;
    ba.coverage = coverage;
    ba.differences = a - b;
    ba.means = (a + b) / 2.0;
    requireVariance(ba.differences, what, "the differences");
    const double n = static_cast<double>(ba.n);
    ba.multiplier = normalQuantile(0.5 + coverage / 2.0);
    ba.sdDifference = std::sqrt(sampleVariance(ba.differences));
    const double d = ba.differences.mean(), s = ba.sdDifference, z = ba.multiplier;
    const double t = studentTQuantile(0.5 + confidence / 2.0, n - 1.0);

    const double seBias = s / std::sqrt(n);
    ba.bias = {d, d - t * seBias, d + t * seBias};
    const double seLimit = s * std::sqrt(1.0 / n + z * z / (2.0 * (n - 1.0)));
    ba.lowerLimit = {d - z * s, d - z * s - t * seLimit, d - z * s + t * seLimit};
    ba.upperLimit = {d + z * s, d + z * s - t * seLimit, d + z * s + t * seLimit};

    // The means have zero variance only if every subject has the same mean; then the
    // proportional-bias regression is undefined and reported as NaN rather than thrown.
    if ((ba.means.array() != ba.means(0)).any()) {
        const LinearRegression fit = simpleRegression(ba.means, ba.differences, "mean");
        ba.proportionalBiasSlope = fit.coefficients[1].estimate;
        ba.proportionalBiasP = fit.coefficients[1].p;
    } else {
        ba.proportionalBiasSlope = ba.proportionalBiasP = std::nan("");
    }
    return ba;
}

Iso20685Check iso20685Check(const Sample& scan, const Sample& reference, double allowableError, double confidence) {
    if (!(allowableError > 0.0)) throw StatsError("ISO 20685-1 check: the allowable error must be positive");
    const TTest paired = pairedTTest(scan, reference, confidence);
    Iso20685Check c;
    c.n = paired.n1;
    c.meanDifference = paired.meanDifference;
    c.ciLower = paired.ciLower;
    c.ciUpper = paired.ciUpper;
    c.allowableError = allowableError;
    c.confidence = confidence;
    c.withinAllowableError = c.ciLower >= -allowableError && c.ciUpper <= allowableError;
    return c;
}

} // namespace soma::stats
