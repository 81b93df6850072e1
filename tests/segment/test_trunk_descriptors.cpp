// Trunk descriptors on profiles given in closed form: where the hip and the min/max ratios are
// taken when the profile's lower end is the crotch's fork, not the trunk's shape.
#include "nodes/measure/trunk_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace soma;

namespace {

/// Slices every 5 mm from the crotch to 0.6 m, axilla at 0.45 m; `circ(s)` is the trunk's own
/// tape, `hip(s)` the tape around trunk and legs. Areas follow the trunk tape (a circle's).
measure::TrunkProfile profile(const std::function<double(double)>& circ, const std::function<double(double)>& hip) {
    constexpr double kPi = 3.14159265358979323846;
    measure::TrunkProfile p;
    p.step = 0.005, p.axilla = 0.45;
    for (int k = 0; (k + 0.5) * p.step < 0.6; ++k) {
        measure::TrunkSlice x;
        x.s = (k + 0.5) * p.step;
        x.circumference = circ(x.s), x.hipCircumference = hip(x.s);
        x.ap = x.lateral = x.circumference / kPi;
        x.area = x.circumference * x.circumference / (4 * kPi);
        p.slices.push_back(x);
    }
    return p;
}

/// A female-like trunk: waist 0.70 m at 0.23 m, chest 0.90 m at 0.38 m; below the waist the
/// trunk's own tape narrows toward the crotch over its lowest 30 mm (the legs take the sides of
/// the hips there), while the tape around trunk and legs keeps widening down to the crotch.
double femaleTrunk(double s) {
    double base = s < 0.23 ? 0.70 + 0.25 * std::pow((0.23 - s) / 0.23, 2) : s < 0.38 ? 0.70 + 0.20 * std::pow((s - 0.23) / 0.15, 2) : 0.90;
    return s < 0.03 ? base - 12.0 * (0.03 - s) : base;
}
double femaleHips(double s) { return s < 0.23 ? 0.70 + 0.25 * std::pow((0.23 - s) / 0.23, 2) : femaleTrunk(s); }

} // namespace

TEST(TrunkDescriptors, HipIsTheTapeAroundTrunkAndLegsAtTheLowestSliceWhenItWidensBelowTheCrotch) {
    measure::TrunkProfile p = profile(femaleTrunk, femaleHips);
    measure::TrunkDescriptors d = measure::trunkDescriptors(p, 0.6);
    // Closed form: the tape around trunk and legs at the lowest slice, s = 2.5 mm; no level
    // below the lowest slice, where nothing was measured.
    EXPECT_NEAR(d.hipGirth, femaleHips(0.0025), 1e-12);
    EXPECT_DOUBLE_EQ(d.hipLevel, 0.0025);
    EXPECT_NEAR(d.waistGirth, 0.70, 1e-4);
    // Between the slices at 0.2275 and 0.2325 m: the vertex of the parabola through the narrowest
    // three, 0.2295 m on this waist, whose two sides curve differently.
    EXPECT_NEAR(d.waistLevel, 0.23, 0.001);
}

TEST(TrunkDescriptors, MinMaxRatiosTakeTheNarrowestSectionAboveTheHipsNotTheCrotchFork) {
    measure::TrunkProfile p = profile(femaleTrunk, femaleHips);
    measure::TrunkDescriptors d = measure::trunkDescriptors(p, 0.6);
    // The trunk's own tape at the lowest slice, 0.945 - 0.33 = 0.615 m, is narrower than the
    // waist, but that is the fork: the ratio is the waist's 0.70 m over the chest's 0.90 m.
    ASSERT_LT(p.slices.front().circumference, 0.70);
    EXPECT_NEAR(d.circMinMaxRatio, 0.70 / 0.90, 1e-3);
    EXPECT_NEAR(d.areaMinMaxRatio, (0.70 * 0.70) / (0.90 * 0.90), 2e-3);
}

TEST(TrunkDescriptors, HipLevelOfAnInteriorMaximumIsTheParabolaVertex) {
    // Hips widest 80 mm above the crotch (a parabola there): the level between samples.
    auto hips = [](double s) { return s < 0.23 ? 1.0 - 6.0 * (s - 0.0812) * (s - 0.0812) : femaleTrunk(s); };
    measure::TrunkProfile p = profile(hips, hips);
    measure::TrunkDescriptors d = measure::trunkDescriptors(p, 0.6);
    EXPECT_NEAR(d.hipLevel, 0.0812, 1e-6);
    EXPECT_NEAR(d.hipGirth, 1.0, 1e-4);
}
