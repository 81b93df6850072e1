#include "nodes/stats/normality.h"

#include "nodes/stats/distributions.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace soma::stats {

namespace {

KolmogorovSmirnovResult ksStatistic(Sample x, double mu, double sigma) {
    std::sort(x.data(), x.data() + x.size());
    KolmogorovSmirnovResult r;
    r.n = static_cast<std::size_t>(x.size());
    r.mean = mu;
    r.sd = sigma;
    const double n = static_cast<double>(r.n);
    for (Eigen::Index i = 0; i < x.size(); ++i) {
        const double f = normalCdf((x(i) - mu) / sigma);
        r.dPlus = std::max(r.dPlus, static_cast<double>(i + 1) / n - f);
        r.dMinus = std::max(r.dMinus, f - static_cast<double>(i) / n);
    }
    r.d = std::max(r.dPlus, r.dMinus);
    r.pKolmogorov = kolmogorovSmirnovP(r.n, r.d);
    return r;
}

} // namespace

KolmogorovSmirnovResult kolmogorovSmirnovNormality(const Sample& x) {
    const std::string what = "Kolmogorov-Smirnov normality test";
    requireSubjects(static_cast<std::size_t>(x.size()), 3, what);
    requireFinite(x, what);
    requireVariance(x, what);
    KolmogorovSmirnovResult r = ksStatistic(x, x.mean(), std::sqrt(sampleVariance(x)));
    r.parametersEstimated = true;
    r.pLilliefors = r.n >= 5 ? lillieforsP(r.n, r.d) : std::numeric_limits<double>::quiet_NaN();
    return r;
}

KolmogorovSmirnovResult kolmogorovSmirnovNormal(const Sample& x, double mu, double sigma) {
    const std::string what = "Kolmogorov-Smirnov test";
    requireSubjects(static_cast<std::size_t>(x.size()), 3, what);
    requireFinite(x, what);
    if (!(sigma > 0.0)) throw StatsError(what + ": sigma must be positive");
    KolmogorovSmirnovResult r = ksStatistic(x, mu, sigma);
    r.parametersEstimated = false;
    r.pLilliefors = std::numeric_limits<double>::quiet_NaN();
    return r;
}

} // namespace soma::stats
