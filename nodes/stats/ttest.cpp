#include "nodes/stats/ttest.h"

#include "nodes/stats/distributions.h"

#include <cmath>

namespace soma::stats {

namespace {

TTest finish(TTest r) {
    r.t = r.meanDifference / r.standardError;
    r.p = studentTTwoSidedP(r.t, r.df);
    const double half = studentTQuantile(0.5 + r.confidence / 2.0, r.df) * r.standardError;
    r.ciLower = r.meanDifference - half;
    r.ciUpper = r.meanDifference + half;
    return r;
}

void checkConfidence(double confidence, const std::string& what) {
    if (!(confidence > 0.0 && confidence < 1.0)) throw StatsError(what + ": confidence level must lie in (0, 1)");
}

void checkGroup(const Sample& x, const std::string& what) {
    requireSubjects(static_cast<std::size_t>(x.size()), 3, what);
    requireFinite(x, what);
}

void checkGroups(const Sample& a, const Sample& b, double confidence, const std::string& what) {
    checkGroup(a, what);
    checkGroup(b, what);
    checkConfidence(confidence, what);
}

// The test of mean(a) - mean(b) with the standard error and degrees of freedom of its kind.
TTest twoSampleTTest(const Sample& a, const Sample& b, double confidence, double standardError, double df) {
    TTest r;
    r.n1 = a.size();
    r.n2 = b.size();
    r.confidence = confidence;
    r.meanDifference = a.mean() - b.mean();
    r.standardError = standardError;
    r.df = df;
    return finish(r);
}

} // namespace

TTest oneSampleTTest(const Sample& x, double mu0, double confidence) {
    const std::string what = "one-sample t test";
    checkGroup(x, what);
    checkConfidence(confidence, what);
    requireVariance(x, what);
    TTest r;
    r.n1 = r.n2 = static_cast<std::size_t>(x.size());
    r.confidence = confidence;
    r.meanDifference = x.mean() - mu0;
    r.standardError = std::sqrt(sampleVariance(x) / static_cast<double>(x.size()));
    r.df = static_cast<double>(x.size()) - 1.0;
    return finish(r);
}

TTest pairedTTest(const Sample& a, const Sample& b, double confidence) {
    const std::string what = "paired t test";
    requireSameLength(a, b, what);
    checkGroups(a, b, confidence, what);
    const Sample d = a - b;
    requireVariance(d, what, "the paired differences");
    return oneSampleTTest(d, 0.0, confidence);
}

TTest studentTTest(const Sample& a, const Sample& b, double confidence) {
    const std::string what = "Student t test";
    checkGroups(a, b, confidence, what);
    const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
    const double pooled = ((na - 1.0) * sampleVariance(a) + (nb - 1.0) * sampleVariance(b)) / (na + nb - 2.0);
    if (pooled == 0.0) throw StatsError(what + ": zero variance in both groups");
    return twoSampleTTest(a, b, confidence, std::sqrt(pooled * (1.0 / na + 1.0 / nb)), na + nb - 2.0);
}

TTest welchTTest(const Sample& a, const Sample& b, double confidence) {
    const std::string what = "Welch t test";
    checkGroups(a, b, confidence, what);
    const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
    const double va = sampleVariance(a) / na, vb = sampleVariance(b) / nb;
    if (va + vb == 0.0) throw StatsError(what + ": zero variance in both groups");
    // Welch (1947) - Satterthwaite (1946) approximate degrees of freedom.
    const double df = (va + vb) * (va + vb) / (va * va / (na - 1.0) + vb * vb / (nb - 1.0));
    return twoSampleTTest(a, b, confidence, std::sqrt(va + vb), df);
}

} // namespace soma::stats
