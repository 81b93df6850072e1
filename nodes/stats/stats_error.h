#pragma once
/// \file stats_error.h
/// \brief The one exception type of the statistics library.

#include <stdexcept>
#include <string>

namespace soma::stats {

/// Thrown when the data cannot support a statistic: too few subjects, zero variance,
/// mismatched lengths, rank-deficient designs. The message says which statistic and why,
/// so it can be shown to a lab user unchanged.
class StatsError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace soma::stats
