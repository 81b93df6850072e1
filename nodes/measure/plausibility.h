#pragma once
/// \file plausibility.h
/// \brief Whether measure.trunk_profiles' values could be a human's: each against the adult range
/// for the subject's stature, and against the body's other values. A wrong surface (a balloon, a
/// fill across a gap, a misplaced trunk) gives numbers that look like numbers; these checks are
/// what stands between them and `reliable = 1`.
///
/// Ranges: the 0.05th to 99.95th percentile of about 14,400 adults (ANSUR II and NHANES
/// 2017-2020, both sexes), widened (scripts/plausibility_ranges.py derives them and counts the
/// share of each survey they flag: at most 0.01%). Within the body: the waist above the hip and
/// below the shoulders, a hip tape that does not span a gap between legs set apart (the section
/// fills at least 90% of it), and a tape that fits its own section's diameters (2 x the larger one at
/// least, pi x the section's diagonal at most: true of every convex section).

#include "nodes/measure/standard_measures.h"
#include "nodes/measure/trunk_profile.h"

#include <map>
#include <string>
#include <vector>

namespace soma::measure {

struct Implausible {
    std::string measure; ///< the summary column, e.g. "waist_girth"
    std::string reason;  ///< "measure ..." or "measure: ...": the column first, then the value and the range it left
};

/// @brief Every check the values fail (empty: plausible).
/// @param d          measure.trunk_profiles' descriptors (trunkDescriptors)
/// @param profile    the profile they come from (its slices give the hip fill and the diameters)
/// @param stature    m, floor to vertex
/// @param bodyVolume m^3, of the closed body
std::vector<Implausible> implausibleValues(const TrunkDescriptors& d, const TrunkProfile& profile, double stature,
                                           double bodyVolume);

/// @brief measure.standard's checks on Table 1 values: each value / stature against the range
/// of 6,068 ANSUR II soldiers' matching measurement (p0.05-p99.95, widened by 15% each way for
/// most, by 10-30% where the survey's definition differs; scripts/plausibility_ranges.py: each
/// flags 0.00% of them);
/// within the body, orders that no ANSUR II soldier breaks (wrist under forearm and neck, ankle
/// under calf, calf and mid-thigh under hip, neck under chest, twice the chest breadth under the
/// chest girth, iliospinale above trochanterion above tibiale), lengths that add up (the arm's
/// three segments against the stature, the leg's segments against the heights), and a girth
/// that fits its own section (2 x its diameter to pi x it, at least pi x its width).
/// Missing values (NaN) are skipped. Humerus, wrist and knee breadths have no survey range.
/// @param values  m, by Table 1 id (Definition::id)
/// @param hulls   each girth's section hull (m, in order around it), by id
/// @param stature m, floor to vertex
std::vector<Implausible> implausibleTable1(const std::map<std::string, double>& values,
                                           const std::map<std::string, std::vector<Point>>& hulls, double stature);

} // namespace soma::measure
