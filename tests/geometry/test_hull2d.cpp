// The planar convex hull against shapes whose hull is known: a square with points inside and on
// its edges, a circle's polygon, and the degenerate inputs a section can give.
#include "geometry/hull2d.h"

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace {

using soma::geometry::convexHull;
using soma::geometry::convexHullIndices;
using soma::geometry::convexHullPerimeter;

TEST(ConvexHull, SquareKeepsItsFourCornersCounterClockwiseAndDropsTheRest) {
    std::vector<std::array<double, 2>> points = {{0.5, 0.5}, {1, 1}, {0, 0},     {1, 0},
                                                 {0.5, 0},   {0, 1}, {0.2, 0.7}, {1, 0.5}};
    const std::vector<std::size_t> hull = convexHullIndices(points);
    ASSERT_EQ(hull.size(), 4u); // edge midpoints are collinear: left out
    const std::vector<std::array<double, 2>> expected = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(points[hull[k]], expected[k]) << k;
    EXPECT_DOUBLE_EQ(convexHullPerimeter(points), 4.0);
}

// A regular 256-gon of radius 0.15 m inside a cloud of interior points: the hull is the polygon,
// its perimeter 2 n r sin(pi / n), within 1e-12 of the closed form.
TEST(ConvexHull, CirclesPolygonPerimeterMatchesTheClosedForm) {
    const int n = 256;
    const double r = 0.15, pi = std::acos(-1.0);
    std::vector<Eigen::Vector2d> points;
    for (int i = 0; i < n; ++i) points.emplace_back(r * std::cos(2 * pi * i / n), r * std::sin(2 * pi * i / n));
    for (int i = 0; i < 100; ++i) points.emplace_back(0.5 * r * std::cos(i), 0.3 * r * std::sin(3.0 * i));
    EXPECT_EQ(convexHull(points).size(), std::size_t(n));
    EXPECT_NEAR(convexHullPerimeter(points), 2 * n * r * std::sin(pi / n), 1e-12);
}

TEST(ConvexHull, FewerThanThreePointsHaveNoPerimeter) {
    EXPECT_EQ(convexHullPerimeter(std::vector<std::array<double, 2>>{}), 0.0);
    EXPECT_EQ(convexHullPerimeter(std::vector<std::array<double, 2>>{{0, 0}, {1, 1}}), 0.0);
    EXPECT_EQ(convexHullIndices(std::vector<std::array<double, 2>>{{1, 1}, {0, 0}}), (std::vector<std::size_t>{1, 0}));
    // Collinear points: the hull is the segment there and back.
    EXPECT_DOUBLE_EQ(convexHullPerimeter(std::vector<std::array<double, 2>>{{0, 0}, {1, 0}, {2, 0}}), 4.0);
}

} // namespace
