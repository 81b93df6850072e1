// Section-loop queries against hand-made loops whose answers follow from their coordinates.
#include "nodes/segment/sections.h"

#include <gtest/gtest.h>

#include <cmath>

namespace soma::segment {
namespace {

SectionLoop loop(std::vector<Vec2> points, std::vector<float> measured) {
    SectionLoop l;
    l.points = std::move(points);
    l.measured = std::move(measured);
    return l;
}

TEST(SectionSides, CentroidsAcrossARectanglesCutAreItsTwoPartsCentres) {
    // [0, 2] x [0, 1] cut at x = 0.5: [0.5, 2] x [0, 1] ahead of +x, [0, 0.5] x [0, 1] behind.
    const auto sides = centroidsAcross({{0, 0}, {2, 0}, {2, 1}, {0, 1}}, Vec2(0.5, 7), Vec2(1, 0));
    ASSERT_TRUE(sides.has_value());
    EXPECT_NEAR((sides->first - Vec2(1.25, 0.5)).norm(), 0, 1e-12);
    EXPECT_NEAR((sides->second - Vec2(0.25, 0.5)).norm(), 0, 1e-12);
    EXPECT_FALSE(centroidsAcross({{0, 0}, {2, 0}, {2, 1}, {0, 1}}, Vec2(3, 0), Vec2(1, 0)).has_value())
        << "nothing ahead of x = 3";
}

TEST(SectionSides, TouchingLegsLoopSplitsIntoEachDiscLessItsCap) {
    // The union of unit discs centred at (+-d, 0), as touching thighs' joined loop: cut at x = 0,
    // each side is its disc less the segment beyond the chord at distance d from its centre
    // (half-angle t = acos d, area t - sin t cos t, first moment 2/3 sin^3 t about the centre),
    // so its centroid lies at x = d + (2/3 sin^3 t) / (pi - t + sin t cos t). 4,000-gon: 1e-6.
    const double d = 0.6, t = std::acos(d), pi = std::acos(-1.0);
    std::vector<Vec2> peanut;
    const int n = 2000;
    for (int i = 0; i < n; ++i) { // right disc's outer arc, then the left's, counter-clockwise
        const double a = -(pi - t) + 2 * (pi - t) * i / n;
        peanut.emplace_back(d + std::cos(a), std::sin(a));
    }
    for (int i = 0; i < n; ++i) {
        const double a = t + 2 * (pi - t) * i / n;
        peanut.emplace_back(-d + std::cos(a), std::sin(a));
    }
    const double x = d + (2.0 / 3.0) * std::pow(std::sin(t), 3) / (pi - t + std::sin(t) * std::cos(t));
    const auto sides = centroidsAcross(peanut, Vec2(0, 0), Vec2(1, 0));
    ASSERT_TRUE(sides.has_value());
    EXPECT_NEAR(sides->first.x(), x, 1e-6);
    EXPECT_NEAR(sides->second.x(), -x, 1e-6);
    EXPECT_NEAR(sides->first.y(), 0, 1e-9);
}

TEST(SectionChords, OuterChordSpansAllLoopsWithTheMeasuredFlagInterpolatedAtItsEnds) {
    // The line x = 0.5 along +y crosses the lower square's bottom edge a quarter of the way from
    // (0, 0) (measured 1) to (2, 0) (measured 0), and the upper square's top edge halfway.
    const std::vector<SectionLoop> loops = {
        loop({{0, 0}, {2, 0}, {2, 1}, {0, 1}}, {1, 0, 1, 1}),
        loop({{-1, 2}, {1, 2}, {1, 3}, {-1, 3}}, {1, 1, 0.5f, 0.5f}),
    };
    const auto ends = outerChord(loops, Vec2(0.5, 1.5), Vec2(0, 1));
    ASSERT_TRUE(ends.has_value());
    EXPECT_DOUBLE_EQ(ends->first, -1.5);
    EXPECT_DOUBLE_EQ(ends->last, 1.5);
    EXPECT_FLOAT_EQ(ends->measuredFirst, 0.75f);
    EXPECT_FLOAT_EQ(ends->measuredLast, 0.5f);
}

TEST(SectionChords, OuterChordMissingEveryLoopIsEmptyAndUnflaggedLoopsCountAsMeasured) {
    const std::vector<SectionLoop> loops = {loop({{0, 0}, {2, 0}, {2, 1}, {0, 1}}, {})};
    EXPECT_FALSE(outerChord(loops, Vec2(3, 0), Vec2(0, 1)).has_value());
    const auto ends = outerChord(loops, Vec2(1, 0.5), Vec2(0, 1));
    ASSERT_TRUE(ends.has_value());
    EXPECT_FLOAT_EQ(ends->measuredFirst, 1.0f);
    EXPECT_FLOAT_EQ(ends->measuredLast, 1.0f);
}

} // namespace
} // namespace soma::segment
