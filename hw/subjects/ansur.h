#pragma once
/// \file ansur.h
/// \brief ANSUR II population statistics (means, SDs, correlations of a few columns) and
/// plausible subjects drawn from them.

#include "hw/subjects/body.h"

#include <array>
#include <cstdint>

namespace soma::hw {

/// Columns, in order: stature, chest, waist, buttock (hip) circumference, biacromial breadth,
/// acromion-radiale and radiale-stylion lengths, crotch height, thigh, calf, biceps (flexed),
/// forearm (flexed) and neck circumference (all mm), weight (0.1 kg).
constexpr int kAnsurColumns = 14;
struct AnsurStatistics {
    std::array<double, kAnsurColumns> mean;
    std::array<double, kAnsurColumns> sd;
    double correlation[kAnsurColumns][kAnsurColumns];
};
/// \brief The survey's means, SDs and correlations for one sex (ANSUR II).
/// \param sex the table to return
const AnsurStatistics& ansurStatistics(Sex sex);

/// \brief Body parameters at the survey means.
/// \param sex the table to use
BodyParameters ansurMeanBody(Sex sex);
/// A subject drawn from the multivariate normal of the survey (Cholesky of the correlation
/// matrix, standard normals from std::mt19937_64(seed) with our own Box-Muller, so the draw is
/// the same on every platform), clamped to +-3 SD; adiposity follows the drawn BMI.
/// \param sex  the table to draw from
/// \param seed the draw; the same seed gives the same body
BodyParameters drawAnsurBody(Sex sex, std::uint64_t seed);

} // namespace soma::hw
