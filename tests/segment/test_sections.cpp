// Section-loop queries against hand-made loops whose answers follow from their coordinates.
#include "nodes/segment/sections.h"

#include <gtest/gtest.h>

namespace soma::segment {
namespace {

SectionLoop loop(std::vector<Vec2> points, std::vector<float> measured) {
    SectionLoop l;
    l.points = std::move(points);
    l.measured = std::move(measured);
    return l;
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
