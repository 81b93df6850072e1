#include "nodes/stats/distributions.h"
#include "geometry/constants.h"

#include "nodes/stats/stats_error.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace soma::stats {

namespace bm = boost::math;

namespace {

using soma::geometry::kPi;

void requirePositive(double df, const char* what) {
    if (!(df > 0.0) || !std::isfinite(df))
        throw StatsError(std::string(what) + ": degrees of freedom must be positive and finite");
}

void requireProbability(double p, const char* what) {
    if (!(p > 0.0 && p < 1.0)) throw StatsError(std::string(what) + ": probability must lie in (0, 1)");
}

} // namespace

double normalCdf(double z) { return bm::cdf(bm::normal(), z); }
double normalSf(double z) { return bm::cdf(bm::complement(bm::normal(), z)); }
double normalQuantile(double p) {
    requireProbability(p, "normalQuantile");
    return bm::quantile(bm::normal(), p);
}

double studentTCdf(double t, double df) {
    requirePositive(df, "studentTCdf");
    return bm::cdf(bm::students_t(df), t);
}

double studentTSf(double t, double df) {
    requirePositive(df, "studentTSf");
    return bm::cdf(bm::complement(bm::students_t(df), t));
}

double studentTTwoSidedP(double t, double df) {
    if (std::isinf(t)) return 0.0;
    return std::min(1.0, 2.0 * studentTSf(std::fabs(t), df));
}

double studentTQuantile(double p, double df) {
    requirePositive(df, "studentTQuantile");
    requireProbability(p, "studentTQuantile");
    return bm::quantile(bm::students_t(df), p);
}

double fisherFCdf(double f, double df1, double df2) {
    requirePositive(df1, "fisherFCdf");
    requirePositive(df2, "fisherFCdf");
    if (f <= 0.0) return 0.0;
    if (std::isinf(f)) return 1.0;
    return bm::cdf(bm::fisher_f(df1, df2), f);
}

double fisherFSf(double f, double df1, double df2) {
    requirePositive(df1, "fisherFSf");
    requirePositive(df2, "fisherFSf");
    if (f <= 0.0) return 1.0;
    if (std::isinf(f)) return 0.0;
    return bm::cdf(bm::complement(bm::fisher_f(df1, df2), f));
}

double fisherFQuantile(double p, double df1, double df2) {
    requirePositive(df1, "fisherFQuantile");
    requirePositive(df2, "fisherFQuantile");
    requireProbability(p, "fisherFQuantile");
    return bm::quantile(bm::fisher_f(df1, df2), p);
}

double chiSquaredSf(double x, double df) {
    requirePositive(df, "chiSquaredSf");
    if (x <= 0.0) return 1.0;
    return bm::cdf(bm::complement(bm::chi_squared(df), x));
}

// Two series for the same function: the alternating one converges fast for large x, the
// Jacobi-theta form for small x, where the alternating terms would cancel.
double kolmogorovCdf(double x) {
    if (x <= 0.0) return 0.0;
    if (x < 1.0) {
        const double w = -kPi * kPi / (8.0 * x * x);
        double sum = 0.0;
        for (int k = 1; k <= 50; k += 2) sum += std::exp(w * k * k);
        return std::sqrt(2.0 * kPi) / x * sum;
    }
    return 1.0 - kolmogorovSf(x);
}

double kolmogorovSf(double x) {
    if (x < 1.0) return 1.0 - kolmogorovCdf(x);
    double sum = 0.0;
    for (int k = 1; k <= 100; ++k) {
        const double term = std::exp(-2.0 * k * k * x * x);
        sum += (k % 2 == 1 ? term : -term);
        if (term < 1e-300) break;
    }
    return 2.0 * sum;
}

namespace {

// H^n by repeated squaring; entries are rescaled by 2^-e whenever they grow, and the
// exponent is carried separately, because H^n overflows double long before n = 1000.
Eigen::MatrixXd scaledPower(const Eigen::MatrixXd& h, std::size_t n, long& exponent2) {
    Eigen::MatrixXd result = Eigen::MatrixXd::Identity(h.rows(), h.cols());
    Eigen::MatrixXd base = h;
    long baseExp = 0;
    exponent2 = 0;
    auto rescale = [](Eigen::MatrixXd& m, long& e) {
        const double peak = m.cwiseAbs().maxCoeff();
        if (peak > 1e100 || (peak > 0.0 && peak < 1e-100)) {
            int shift = 0;
            std::frexp(peak, &shift);
            m = m * std::ldexp(1.0, -shift);
            e += shift;
        }
    };
    while (n > 0) {
        if (n & 1U) {
            result = result * base;
            exponent2 += baseExp;
            rescale(result, exponent2);
        }
        n >>= 1U;
        if (n > 0) {
            base = base * base;
            baseExp *= 2;
            rescale(base, baseExp);
        }
    }
    return result;
}

} // namespace

double kolmogorovSmirnovCdf(std::size_t n, double d) {
    if (n == 0) throw StatsError("kolmogorovSmirnovCdf: n must be positive");
    const double nd = static_cast<double>(n) * d;
    if (d <= 0.5 / static_cast<double>(n)) return 0.0; // D_n >= 1/(2n) always
    if (d >= 1.0) return 1.0;
    // Marsaglia, Tsang & Wang (2003), section 2: P(D_n < d) = n!/n^n * (H^n)_{kk}.
    const auto k = static_cast<long>(nd) + 1;
    const long m = 2 * k - 1;
    const double h = static_cast<double>(k) - nd;
    Eigen::MatrixXd H(m, m);
    for (long i = 0; i < m; ++i)
        for (long j = 0; j < m; ++j) H(i, j) = (i - j + 1 < 0) ? 0.0 : 1.0;
    for (long i = 0; i < m; ++i) {
        H(i, 0) -= std::pow(h, static_cast<double>(i + 1));
        H(m - 1, i) -= std::pow(h, static_cast<double>(m - i));
    }
    if (2.0 * h - 1.0 > 0.0) H(m - 1, 0) += std::pow(2.0 * h - 1.0, static_cast<double>(m));
    for (long i = 0; i < m; ++i)
        for (long j = 0; j < m; ++j)
            if (i - j + 1 > 0) H(i, j) /= std::tgamma(static_cast<double>(i - j + 2));
    long exponent2 = 0;
    const Eigen::MatrixXd Q = scaledPower(H, n, exponent2);
    const double qkk = Q(k - 1, k - 1);
    if (qkk <= 0.0) return 0.0;
    const double dn = static_cast<double>(n);
    const double logP =
        std::log(qkk) + static_cast<double>(exponent2) * std::log(2.0) + std::lgamma(dn + 1.0) - dn * std::log(dn);
    return std::min(1.0, std::exp(logP));
}

double kolmogorovSmirnovP(std::size_t n, double d) { return std::max(0.0, 1.0 - kolmogorovSmirnovCdf(n, d)); }

double lillieforsP(std::size_t n, double d) {
    if (n < 5) throw StatsError("Lilliefors test: needs at least 5 observations");
    const double dn = static_cast<double>(n);
    // Dallal & Wilkinson fitted their formula for n <= 100; beyond it they rescale D.
    double kd = d;
    double nd = dn;
    if (n > 100) {
        kd = d * std::pow(dn / 100.0, 0.49);
        nd = 100.0;
    }
    double p = std::exp(-7.01256 * kd * kd * (nd + 2.78019) + 2.99587 * kd * std::sqrt(nd + 2.78019) - 0.122119 +
                        0.974598 / std::sqrt(nd) + 1.67997 / nd);
    if (p <= 0.1) return p;
    // Above 0.1 the D-W formula is poor; Stephens (1974) modified statistic, nortest's fit.
    const double kk = (std::sqrt(dn) - 0.01 + 0.85 / std::sqrt(dn)) * d;
    if (kk <= 0.302) return 1.0;
    if (kk <= 0.5)
        return 2.76773 - 19.828315 * kk + 80.709644 * kk * kk - 138.55152 * std::pow(kk, 3) +
               81.218052 * std::pow(kk, 4);
    if (kk <= 0.9)
        return -4.901232 + 40.662806 * kk - 97.490286 * kk * kk + 94.029866 * std::pow(kk, 3) -
               32.355711 * std::pow(kk, 4);
    if (kk <= 1.31)
        return 6.198765 - 19.558097 * kk + 23.186922 * kk * kk - 12.234627 * std::pow(kk, 3) +
               2.423045 * std::pow(kk, 4);
    return 0.0; // D-W said p > 0.1 but the statistic is extreme: nortest reports 0 here
}

} // namespace soma::stats
