#include "nodes/stats/correlation.h"

#include "nodes/stats/distributions.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace soma::stats {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double pearsonR(const Sample& x, const Sample& y) {
    const Eigen::ArrayXd dx = x.array() - x.mean();
    const Eigen::ArrayXd dy = y.array() - y.mean();
    const double r = (dx * dy).sum() / std::sqrt(dx.square().sum() * dy.square().sum());
    return std::clamp(r, -1.0, 1.0); // rounding can push |r| a hair past 1
}

void checkPair(const Sample& x, const Sample& y, const std::string& what) {
    requireSameLength(x, y, what);
    requireSubjects(static_cast<std::size_t>(x.size()), 3, what);
    requireFinite(x, what);
    requireFinite(y, what);
    requireVariance(x, what, "the first variable");
    requireVariance(y, what, "the second variable");
}

// t test of H0: rho = 0 and Fisher-z interval with the given standard-error factor.
Correlation inference(double r, std::size_t n, double confidence, double seFactor) {
    Correlation c;
    c.n = n;
    c.r = r;
    c.confidence = confidence;
    c.df = static_cast<double>(n) - 2.0;
    if (std::fabs(r) >= 1.0) {
        c.t = std::copysign(std::numeric_limits<double>::infinity(), r);
        c.p = 0.0;
    } else {
        c.t = r * std::sqrt(c.df / (1.0 - r * r));
        c.p = studentTTwoSidedP(c.t, c.df);
    }
    if (n > 3 && std::fabs(r) < 1.0) {
        const double z = std::atanh(r);
        const double half =
            normalQuantile(0.5 + confidence / 2.0) * std::sqrt(seFactor / (static_cast<double>(n) - 3.0));
        c.ciLower = std::tanh(z - half);
        c.ciUpper = std::tanh(z + half);
    } else if (n > 3) {
        c.ciLower = c.ciUpper = r;
    } else {
        c.ciLower = c.ciUpper = kNaN;
    }
    return c;
}

void checkConfidence(double confidence) {
    if (!(confidence > 0.0 && confidence < 1.0)) throw StatsError("confidence level must lie in (0, 1)");
}

} // namespace

Correlation pearson(const Sample& x, const Sample& y, double confidence) {
    checkPair(x, y, "Pearson correlation");
    checkConfidence(confidence);
    return inference(pearsonR(x, y), static_cast<std::size_t>(x.size()), confidence, 1.0);
}

Correlation spearman(const Sample& x, const Sample& y, double confidence) {
    checkPair(x, y, "Spearman correlation");
    checkConfidence(confidence);
    const double rho = pearsonR(averageRanks(x), averageRanks(y));
    return inference(rho, static_cast<std::size_t>(x.size()), confidence, 1.06);
}

namespace {

void pairwisePresent(const Eigen::MatrixXd& data, Eigen::Index a, Eigen::Index b, Sample& x, Sample& y) {
    std::vector<double> xs, ys;
    for (Eigen::Index i = 0; i < data.rows(); ++i) {
        if (std::isnan(data(i, a)) || std::isnan(data(i, b))) continue;
        xs.push_back(data(i, a));
        ys.push_back(data(i, b));
    }
    x = Eigen::Map<Sample>(xs.data(), static_cast<Eigen::Index>(xs.size()));
    y = Eigen::Map<Sample>(ys.data(), static_cast<Eigen::Index>(ys.size()));
}

} // namespace

CorrelationMatrix correlationMatrix(const Eigen::MatrixXd& data, const std::vector<std::string>& names,
                                    CorrelationMethod method, double confidence) {
    const auto k = data.cols();
    if (static_cast<std::size_t>(k) != names.size())
        throw StatsError("correlation matrix: " + std::to_string(names.size()) + " names for " + std::to_string(k) +
                         " columns");
    CorrelationMatrix m;
    m.names = names;
    m.method = method;
    m.r = m.p = m.ciLower = m.ciUpper = Eigen::MatrixXd::Identity(k, k);
    m.p.diagonal().setZero();
    m.n = Eigen::MatrixXi::Zero(k, k);
    for (Eigen::Index a = 0; a < k; ++a) {
        for (Eigen::Index b = a; b < k; ++b) {
            Sample x, y;
            pairwisePresent(data, a, b, x, y);
            m.n(a, b) = m.n(b, a) = static_cast<int>(x.size());
            if (a == b) continue;
            try {
                const Correlation c =
                    method == CorrelationMethod::Pearson ? pearson(x, y, confidence) : spearman(x, y, confidence);
                m.r(a, b) = m.r(b, a) = c.r;
                m.p(a, b) = m.p(b, a) = c.p;
                m.ciLower(a, b) = m.ciLower(b, a) = c.ciLower;
                m.ciUpper(a, b) = m.ciUpper(b, a) = c.ciUpper;
            } catch (const StatsError& e) {
                throw StatsError("correlation matrix, " + names[a] + " vs " + names[b] + ": " + e.what());
            }
        }
    }
    return m;
}

} // namespace soma::stats
