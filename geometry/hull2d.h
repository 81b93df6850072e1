#pragma once
/// \file hull2d.h
/// \brief The convex hull of points in a plane (Andrew's monotone chain), for tape measures:
/// a tape around a body's section follows the hull of its outline.
///
/// CGAL's convex_hull_2 computes the same; these few lines keep CGAL's headers out of the many
/// units that take a tape (the tree must build on two cores), and work on any 2D point type.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <vector>

namespace soma::geometry {

/// \brief Indices of the hull's corners, counter-clockwise from the lowest-x point, collinear
/// points left out; fewer than three points come back as they are (sorted by x, then y).
/// \tparam P a 2D point with p[0] and p[1] (std::array<double, 2>, Eigen::Vector2d)
/// \param points the points, in any unit; duplicates are allowed
/// \return indices into `points`; empty for no points
template <class P>
std::vector<std::size_t> convexHullIndices(const std::vector<P>& points) {
    std::vector<std::size_t> order(points.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return points[a][0] < points[b][0] || (points[a][0] == points[b][0] && points[a][1] < points[b][1]);
    });
    auto turn = [&](std::size_t o, std::size_t a, std::size_t b) {
        const P &po = points[o], &pa = points[a], &pb = points[b];
        return (pa[0] - po[0]) * (pb[1] - po[1]) - (pa[1] - po[1]) * (pb[0] - po[0]);
    };
    std::vector<std::size_t> hull(2 * order.size());
    std::size_t k = 0;
    for (std::size_t i : order) {
        while (k >= 2 && turn(hull[k - 2], hull[k - 1], i) <= 0) --k;
        hull[k++] = i;
    }
    for (std::size_t at = order.size() - 1, lower = k + 1; at-- > 0;) {
        const std::size_t i = order[at];
        while (k >= lower && turn(hull[k - 2], hull[k - 1], i) <= 0) --k;
        hull[k++] = i;
    }
    hull.resize(k > 1 ? k - 1 : k); // the chain ends where it began
    return hull;
}

/// \brief The hull's corners themselves, in the order of convexHullIndices.
/// \param points the points, in any unit
template <class P>
std::vector<P> convexHull(const std::vector<P>& points) {
    std::vector<P> hull;
    for (std::size_t i : convexHullIndices(points)) hull.push_back(points[i]);
    return hull;
}

/// \brief Length of the closed hull (a tape's length around the points).
/// \param points the points, in any unit (metres for a section's outline)
/// \return the perimeter in the points' unit; 0 for fewer than three points
template <class P>
double convexHullPerimeter(const std::vector<P>& points) {
    if (points.size() < 3) return 0;
    const std::vector<std::size_t> hull = convexHullIndices(points);
    double length = 0;
    for (std::size_t k = 0; k < hull.size(); ++k) {
        const P &a = points[hull[k]], &b = points[hull[(k + 1) % hull.size()]];
        length += std::hypot(double(b[0]) - double(a[0]), double(b[1]) - double(a[1]));
    }
    return length;
}

} // namespace soma::geometry
