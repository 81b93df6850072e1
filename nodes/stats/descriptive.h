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

/// Needs at least 3 values (skewness is undefined below) and rejects non-finite values.
Descriptives describe(const Sample& x);

double mean(const Sample& x);
double sampleVariance(const Sample& x);  ///< n - 1 denominator
/// Quantile by linear interpolation (type 7); p in [0, 1].
double quantile(Sample x, double p);
/// Ranks 1..n, ties get their average rank (as Spearman's rho requires).
Sample averageRanks(const Sample& x);

// Checks that throw StatsError naming the statistic (`what`) so messages read e.g.
// "paired t test: needs at least 3 subjects, got 2".
void requireSubjects(std::size_t n, std::size_t minimum, const std::string& what);
void requireSameLength(const Sample& a, const Sample& b, const std::string& what);
void requireFinite(const Sample& x, const std::string& what);
void requireVariance(const Sample& x, const std::string& what, const std::string& name = "");

}  // namespace soma::stats
