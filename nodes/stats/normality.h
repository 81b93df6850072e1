#pragma once
/// \file normality.h
/// \brief Kolmogorov-Smirnov test of normality, with the Lilliefors p value.

#include "nodes/stats/descriptive.h"

namespace soma::stats {

struct KolmogorovSmirnovResult {
    std::size_t n = 0;
    double d = 0;            ///< sup |F_n - F|
    double dPlus = 0;        ///< sup (F_n - F)
    double dMinus = 0;       ///< sup (F - F_n)
    double mean = 0, sd = 0; ///< the normal the sample was compared with
    /// P(D_n >= d) from the exact KS distribution, treating mean and SD as known. With
    /// estimated parameters this is conservative (too large); it is what scipy.stats.kstest
    /// with args=(mean, sd) reports and what older papers call "the K-S test".
    double pKolmogorov = 0;
    /// Lilliefors p value (Dallal-Wilkinson, as nortest::lillie.test); NaN when the mean and
    /// SD were given rather than estimated, or n < 5.
    double pLilliefors = 0;
    bool parametersEstimated = true;
};

/// \brief Normality test against N(mean(x), sd(x)^2): report pLilliefors (the valid one).
/// \param x the sample
/// \throw StatsError for fewer than 3 values, a non-finite one, or values all equal
KolmogorovSmirnovResult kolmogorovSmirnovNormality(const Sample& x);

/// \brief One-sample KS test against a fully specified N(mu, sigma^2): pKolmogorov is exact.
/// \param x     the sample
/// \param mu    the null's mean
/// \param sigma the null's SD, > 0
/// \throw StatsError for fewer than 3 values, a non-finite one, or sigma not positive
KolmogorovSmirnovResult kolmogorovSmirnovNormal(const Sample& x, double mu, double sigma);

} // namespace soma::stats
