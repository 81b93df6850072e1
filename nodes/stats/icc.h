#pragma once
/// \file icc.h
/// \brief Intraclass correlation coefficients (all six Shrout-Fleiss forms) and Cronbach's
/// alpha for repeated or multi-rater measurements.
///
/// Input is a complete subjects x raters matrix (rows: subjects or targets; columns: raters,
/// methods or trials). Remove incomplete subjects first (table.h: listwiseComplete); the
/// ANOVA identities below hold only for balanced data.

#include "nodes/stats/stats_error.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <string>

namespace soma::stats {

/// Shrout & Fleiss (1979) forms, in the order of their Table 4 and of psych::ICC.
enum class IccForm {
    Icc1_1, ///< one-way random, single rater          McGraw-Wong ICC(1)
    Icc2_1, ///< two-way random, absolute agreement   McGraw-Wong ICC(A,1)
    Icc3_1, ///< two-way mixed, consistency            McGraw-Wong ICC(C,1)
    Icc1_k, ///< one-way random, mean of k raters      McGraw-Wong ICC(k)
    Icc2_k, ///< two-way random, absolute, mean of k   McGraw-Wong ICC(A,k)
    Icc3_k, ///< two-way mixed, consistency, mean of k McGraw-Wong ICC(C,k)
};

struct IccEstimate {
    IccForm form = IccForm::Icc1_1;
    std::string shroutFleissName; ///< "ICC(2,1)"
    std::string mcGrawWongName;   ///< "ICC(A,1)"
    std::string psychName;        ///< "ICC2", as psych::ICC labels it
    std::string model;            ///< "two-way random, absolute agreement, single rater"
    double value = 0;
    double f = 0, df1 = 0, df2 = 0, p = 0; ///< F test of H0: ICC = 0
    double lower = 0, upper = 0;           ///< confidence interval
};

/// Two-way ANOVA without replication (Shrout & Fleiss's notation in comments).
struct IccAnova {
    std::size_t subjects = 0, raters = 0;
    double msBetweenSubjects = 0; ///< BMS, df n - 1
    double msWithinSubjects = 0;  ///< WMS, df n (k - 1), the one-way residual
    double msBetweenRaters = 0;   ///< JMS, df k - 1
    double msResidual = 0;        ///< EMS, df (n - 1)(k - 1)
};

struct IccResult {
    IccAnova anova;
    double confidence = 0.95;
    std::array<IccEstimate, 6> estimates;
    /// \brief The estimate of one form.
    /// \param form any of the six
    const IccEstimate& operator[](IccForm form) const { return estimates[static_cast<std::size_t>(form)]; }
};

/// \brief All six ICCs with F tests and confidence intervals computed as psych::ICC (Revelle) does:
/// exact F-based limits for the one-way and consistency forms (Shrout & Fleiss 1979, eqs. 6,
/// 8 and their k-rater versions; McGraw & Wong 1996, Table 7) and the Satterthwaite
/// approximation for absolute agreement (Shrout & Fleiss eq. 7 / McGraw & Wong Case 2A).
/// Needs >= 3 subjects, >= 2 raters, finite values and nonzero between-subject variance.
/// \param ratings    subjects x raters, no missing value
/// \param confidence the intervals' level, in (0, 1)
/// \throw StatsError for fewer than 3 subjects or 2 raters, a non-finite value, a level outside
///        (0, 1), zero between-subject variance, or zero residual variance (raters agree exactly)
IccResult intraclassCorrelation(const Eigen::MatrixXd& ratings, double confidence = 0.95);

/// Cronbach's alpha of the columns (items, trials or raters) of a subjects x items matrix.
struct CronbachAlpha {
    std::size_t subjects = 0, items = 0;
    double alpha = 0;             ///< k/(k-1) (1 - sum var_j / var(total)), "raw_alpha"
    double standardizedAlpha = 0; ///< k rbar / (1 + (k-1) rbar), "std.alpha"
    double meanInterItemR = 0;    ///< rbar
};

/// \brief Cronbach's raw and standardised alpha and the mean inter-item correlation.
/// \param items subjects x items, no missing value
/// \throw StatsError for fewer than 3 subjects or 2 items, a non-finite value, or an item with
///        zero variance
CronbachAlpha cronbachAlpha(const Eigen::MatrixXd& items);

} // namespace soma::stats
