#pragma once
/// \file descriptive.h
/// \brief Descriptive statistics of one measurement, ranks, and the input checks shared by
/// every statistic in this library.

#include "nodes/stats/stats_error.h"

#include <Eigen/Core>

#include <cstddef>
#include <string>

namespace soma::stats {

/// One measurement over subjects. Missing values must have been removed (see table.h).
using Sample = Eigen::VectorXd;

/// Summary of one sample. Variance and SD use n - 1; quartiles use linear interpolation
/// between order statistics (Hyndman & Fan type 7, the default of R and NumPy); skewness and
/// excess kurtosis are the bias-adjusted G1 and G2 (Joanes & Gill 1998), as SPSS and
/// scipy.stats.skew/kurtosis(bias=False) report them.
struct Descriptives {
    std::size_t n = 0;
    double mean = 0, sd = 0, variance = 0, standardError = 0;
    double min = 0, q1 = 0, median = 0, q3 = 0, max = 0;
    double skewness = 0, excessKurtosis = 0;
};

/// \brief The summary of one sample (see Descriptives).
/// Needs at least 3 values (skewness is undefined below) and rejects non-finite values.
/// \param x the sample
/// \throw StatsError for fewer than 3 values or a non-finite one
Descriptives describe(const Sample& x);

/// \brief The arithmetic mean.
/// \param x the sample
/// \throw StatsError for an empty sample
double mean(const Sample& x);
/// \brief The unbiased variance.
/// \param x the sample
/// \throw StatsError for fewer than 2 values
double sampleVariance(const Sample& x); ///< n - 1 denominator
/// \brief Quantile by linear interpolation (type 7); p in [0, 1].
/// \param x the sample (taken by value: it is sorted)
/// \param p the probability, in [0, 1]
/// \throw StatsError for an empty sample or p outside [0, 1]
double quantile(Sample x, double p);
/// \brief Ranks 1..n, ties get their average rank (as Spearman's rho requires).
/// \param x the sample
Sample averageRanks(const Sample& x);

// Checks that throw StatsError naming the statistic (`what`) so messages read e.g.
// "paired t test: needs at least 3 subjects, got 2".
/// \brief Checks that there are at least `minimum` subjects.
/// \param n       the subjects there are
/// \param minimum the subjects needed
/// \param what    the statistic, to start the message
/// \throw StatsError when n < minimum
void requireSubjects(std::size_t n, std::size_t minimum, const std::string& what);
/// \brief Checks that two samples pair up.
/// \param a    the first sample
/// \param b    the second sample
/// \param what the statistic, to start the message
/// \throw StatsError when their lengths differ
void requireSameLength(const Sample& a, const Sample& b, const std::string& what);
/// \brief Checks that no value is NaN or infinite.
/// \param x    the sample
/// \param what the statistic, to start the message
/// \throw StatsError for a non-finite value
void requireFinite(const Sample& x, const std::string& what);
/// \brief Checks that the values are not all equal (exact equality: any spread passes).
/// \param x    the sample; an empty one passes
/// \param what the statistic, to start the message
/// \param name what the sample is, for the message ("the differences"); empty: not said
/// \throw StatsError when every value equals the first
void requireVariance(const Sample& x, const std::string& what, const std::string& name = "");

} // namespace soma::stats
