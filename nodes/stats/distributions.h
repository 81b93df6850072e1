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

double normalCdf(double z);
double normalSf(double z);                 ///< 1 - Phi(z), accurate in the upper tail
double normalQuantile(double p);           ///< Phi^{-1}(p)

double studentTCdf(double t, double df);
double studentTSf(double t, double df);
double studentTTwoSidedP(double t, double df);  ///< P(|T| >= |t|)
double studentTQuantile(double p, double df);

double fisherFCdf(double f, double df1, double df2);
double fisherFSf(double f, double df1, double df2);  ///< P(F >= f), the F-test p value
double fisherFQuantile(double p, double df1, double df2);

double chiSquaredSf(double x, double df);

/// Limiting Kolmogorov distribution: P(K <= x) with K = sup|B(t)| of a Brownian bridge.
double kolmogorovCdf(double x);
double kolmogorovSf(double x);

/// Exact P(D_n < d) for the two-sided one-sample KS statistic with a fully specified
/// continuous null (Marsaglia, Tsang & Wang 2003, J. Stat. Softw. 8(18)).
double kolmogorovSmirnovCdf(std::size_t n, double d);
/// Two-sided p value P(D_n >= d); absolute accuracy ~1e-13.
double kolmogorovSmirnovP(std::size_t n, double d);

/// Lilliefors p value for D computed against a normal with estimated mean and SD.
/// Dallal & Wilkinson (1986, Am. Stat. 40:294) closed form for p <= 0.1 (with their scaling
/// for n > 100), and Stephens' modified statistic polynomial above 0.1, exactly as in
/// nortest::lillie.test (Gross & Ligges). Requires n >= 5.
double lillieforsP(std::size_t n, double d);

}  // namespace soma::stats
