#pragma once
/// \file distributions.h
/// \brief CDFs, survival functions and quantiles of the distributions the tests need.
///
/// Normal, Student t, F and chi-square come from Boost.Math (boost/math/distributions, present
/// on Debian via libboost-dev), which evaluates the regularized incomplete beta and gamma
/// functions to full double precision; we do not hand-roll those. Upper tails are taken with
/// boost::math::complement so that small p values keep their relative precision.
///
/// Boost 1.74 has no finite-n Kolmogorov-Smirnov distribution, so this file implements it:
/// the exact two-sided one-sample distribution of D_n by Marsaglia, Tsang & Wang (2003),
/// the limiting Kolmogorov distribution, and Lilliefors p values by the Dallal & Wilkinson
/// (1986) approximation as used in R's nortest::lillie.test.

#include <cstddef>

namespace soma::stats {

/// \brief The standard normal CDF Phi(z).
/// \param z any value
double normalCdf(double z);
/// \brief The standard normal survival function.
/// \param z any value
double normalSf(double z); ///< 1 - Phi(z), accurate in the upper tail
/// \brief The standard normal quantile.
/// \param p the probability, in (0, 1)
/// \throw StatsError for p outside (0, 1)
double normalQuantile(double p); ///< Phi^{-1}(p)

/// \brief Student's t CDF P(T <= t).
/// \param t  any value
/// \param df degrees of freedom, positive and finite
/// \throw StatsError for df not positive and finite
double studentTCdf(double t, double df);
/// \brief Student's t survival function P(T >= t).
/// \param t  any value
/// \param df degrees of freedom, positive and finite
/// \throw StatsError for df not positive and finite
double studentTSf(double t, double df);
/// \brief The two-sided p value of a t statistic.
/// \param t  any value
/// \param df degrees of freedom, positive and finite
/// \throw StatsError for df not positive and finite
double studentTTwoSidedP(double t, double df); ///< P(|T| >= |t|)
/// \brief Student's t quantile.
/// \param p  the probability, in (0, 1)
/// \param df degrees of freedom, positive and finite
/// \throw StatsError for p outside (0, 1) or df not positive and finite
double studentTQuantile(double p, double df);

/// \brief Fisher's F CDF P(F <= f).
/// \param f   any value (0 at or below 0)
/// \param df1 numerator degrees of freedom, positive and finite
/// \param df2 denominator degrees of freedom, positive and finite
/// \throw StatsError for a df not positive and finite
double fisherFCdf(double f, double df1, double df2);
/// \brief Fisher's F survival function.
/// \param f   any value
/// \param df1 numerator degrees of freedom, positive and finite
/// \param df2 denominator degrees of freedom, positive and finite
/// \throw StatsError for a df not positive and finite
double fisherFSf(double f, double df1, double df2); ///< P(F >= f), the F-test p value
/// \brief Fisher's F quantile.
/// \param p   the probability, in (0, 1)
/// \param df1 numerator degrees of freedom, positive and finite
/// \param df2 denominator degrees of freedom, positive and finite
/// \throw StatsError for p outside (0, 1) or a df not positive and finite
double fisherFQuantile(double p, double df1, double df2);

/// \brief The chi-squared survival function P(X >= x).
/// \param x  any value
/// \param df degrees of freedom, positive and finite
/// \throw StatsError for df not positive and finite
double chiSquaredSf(double x, double df);

/// \brief Limiting Kolmogorov distribution: P(K <= x) with K = sup|B(t)| of a Brownian bridge.
/// \param x any value (0 at or below 0)
double kolmogorovCdf(double x);
/// \brief 1 - kolmogorovCdf(x), accurate in the upper tail.
/// \param x any value
double kolmogorovSf(double x);

/// \brief Exact P(D_n < d) for the two-sided one-sample KS statistic with a fully specified
/// continuous null (Marsaglia, Tsang & Wang 2003, J. Stat. Softw. 8(18)).
/// \param n the sample size, > 0
/// \param d the statistic
/// \throw StatsError for n = 0
double kolmogorovSmirnovCdf(std::size_t n, double d);
/// \brief Two-sided p value P(D_n >= d); absolute accuracy ~1e-13.
/// \param n the sample size, > 0
/// \param d the statistic
/// \throw StatsError for n = 0
double kolmogorovSmirnovP(std::size_t n, double d);

/// \brief Lilliefors p value for D computed against a normal with estimated mean and SD.
/// Dallal & Wilkinson (1986, Am. Stat. 40:294) closed form for p <= 0.1 (with their scaling
/// for n > 100), and Stephens' modified statistic polynomial above 0.1, exactly as in
/// nortest::lillie.test (Gross & Ligges). Requires n >= 5.
/// \param n the sample size
/// \param d the KS statistic against the fitted normal
/// \throw StatsError for n < 5
double lillieforsP(std::size_t n, double d);

} // namespace soma::stats
