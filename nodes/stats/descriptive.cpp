#include "nodes/stats/descriptive.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace soma::stats {

void requireSubjects(std::size_t n, std::size_t minimum, const std::string& what) {
    if (n < minimum)
        throw StatsError(what + ": needs at least " + std::to_string(minimum) + " subjects, got " + std::to_string(n));
}

void requireSameLength(const Sample& a, const Sample& b, const std::string& what) {
    if (a.size() != b.size())
        throw StatsError(what + ": mismatched lengths (" + std::to_string(a.size()) + " vs " +
                         std::to_string(b.size()) + ")");
}

void requireFinite(const Sample& x, const std::string& what) {
    if (!x.allFinite()) throw StatsError(what + ": non-finite value (remove missing values first)");
}

void requireVariance(const Sample& x, const std::string& what, const std::string& name) {
    // Exact equality is the right test: any spread at all gives a defined statistic, and a
    // tolerance would reject legitimately tiny measurement differences (e.g. in metres).
    if (x.size() > 0 && (x.array() == x(0)).all())
        throw StatsError(what + ": zero variance" + (name.empty() ? "" : " in " + name) + " (all values equal " +
                         std::to_string(x(0)) + ")");
}

double mean(const Sample& x) {
    if (x.size() == 0) throw StatsError("mean: empty sample");
    return x.mean();
}

double sampleVariance(const Sample& x) {
    if (x.size() < 2) throw StatsError("variance: needs at least 2 values");
    // Two-pass: subtract the mean first so large offsets (stature in mm) lose no digits.
    const double m = x.mean();
    return (x.array() - m).square().sum() / static_cast<double>(x.size() - 1);
}

double quantile(Sample x, double p) {
    if (x.size() == 0) throw StatsError("quantile: empty sample");
    if (!(p >= 0.0 && p <= 1.0)) throw StatsError("quantile: p must lie in [0, 1]");
    std::sort(x.data(), x.data() + x.size());
    const double h = (static_cast<double>(x.size()) - 1.0) * p;
    const auto lo = static_cast<Eigen::Index>(std::floor(h));
    const Eigen::Index hi = std::min<Eigen::Index>(lo + 1, x.size() - 1);
    return x(lo) + (h - static_cast<double>(lo)) * (x(hi) - x(lo));
}

Sample averageRanks(const Sample& x) {
    const auto n = static_cast<std::size_t>(x.size());
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x(a) < x(b); });
    Sample ranks(x.size());
    for (std::size_t i = 0; i < n;) {
        std::size_t j = i;
        while (j + 1 < n && x(order[j + 1]) == x(order[i])) ++j;
        const double tiedRank = 0.5 * static_cast<double>(i + j) + 1.0;
        for (std::size_t t = i; t <= j; ++t) ranks(order[t]) = tiedRank;
        i = j + 1;
    }
    return ranks;
}

namespace {

// Central moments m2, m3, m4 with the 1/n denominator used by G1 and G2.
struct CentralMoments {
    double m2, m3, m4;
};

CentralMoments centralMoments(const Sample& x) {
    const Eigen::ArrayXd d = x.array() - x.mean();
    const double n = static_cast<double>(x.size());
    return {d.square().sum() / n, d.cube().sum() / n, d.square().square().sum() / n};
}

} // namespace

Descriptives describe(const Sample& x) {
    requireSubjects(static_cast<std::size_t>(x.size()), 3, "descriptive statistics");
    requireFinite(x, "descriptive statistics");
    Descriptives d;
    d.n = static_cast<std::size_t>(x.size());
    const double n = static_cast<double>(d.n);
    d.mean = x.mean();
    d.variance = sampleVariance(x);
    d.sd = std::sqrt(d.variance);
    d.standardError = d.sd / std::sqrt(n);
    d.min = x.minCoeff();
    d.max = x.maxCoeff();
    d.q1 = quantile(x, 0.25);
    d.median = quantile(x, 0.5);
    d.q3 = quantile(x, 0.75);
    const CentralMoments m = centralMoments(x);
    if (m.m2 > 0.0) {
        const double g1 = m.m3 / std::pow(m.m2, 1.5);
        d.skewness = g1 * std::sqrt(n * (n - 1.0)) / (n - 2.0);
        if (d.n >= 4) {
            const double g2 = m.m4 / (m.m2 * m.m2) - 3.0;
            d.excessKurtosis = (n - 1.0) / ((n - 2.0) * (n - 3.0)) * ((n + 1.0) * g2 + 6.0);
        } else {
            d.excessKurtosis = std::nan("");
        }
    } else {
        d.skewness = d.excessKurtosis = std::nan("");
    }
    return d;
}

} // namespace soma::stats
