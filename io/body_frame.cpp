#include "io/body_frame.h"
#include "io/mesh_io.h"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace soma::io {
namespace {

constexpr double kFootSlab = 0.015;                    ///< of the extent: the end slabs whose footprints are compared
constexpr double kFootRatio = 1.5;                     ///< one footprint this many times the other decides the sign
constexpr double kEndSlab = 0.04;                      ///< of the extent, left out of the centroid at each end
constexpr double kAxisMargin = 1.15;                   ///< best spread over the next below this: not confident
constexpr double kCentroidMargin = 0.01;               ///< centroid this close to mid-height: not confident
constexpr double kMinStature = 0.3, kMaxStature = 2.6; ///< m, as checkBodyExtent

int axisIndex(UpAxis up) {
    switch (up) {
    case UpAxis::X:
    case UpAxis::NegX: return 0;
    case UpAxis::Y:
    case UpAxis::NegY: return 1;
    default: return 2;
    }
}

/// Surface samples: triangle centroids weighted by area, or the points of a point cloud.
struct Samples {
    std::vector<Vec3f> at;
    std::vector<double> weight;
};

Samples samplesOf(const Mesh& mesh) {
    Samples s;
    if (mesh.triangles.empty()) {
        s.at = mesh.positions;
        s.weight.assign(s.at.size(), 1.0);
        return s;
    }
    s.at.reserve(mesh.triangles.size()), s.weight.reserve(mesh.triangles.size());
    for (const Triangle& t : mesh.triangles)
        s.weight.push_back(triangleArea(mesh, t)), s.at.push_back(triangleCentroid(mesh, t));
    return s;
}

/// The 0.1% and 99.9% quantiles of the vertices along `axis`: a few scanner outliers thrown
/// 15 cm along their rays do not stretch the body.
std::pair<double, double> robustRange(const Mesh& mesh, int axis) {
    std::vector<float> c(mesh.positions.size());
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = mesh.positions[i][axis];
    const std::size_t lo = c.size() / 1000, hi = c.size() - 1 - c.size() / 1000;
    std::nth_element(c.begin(), c.begin() + lo, c.end());
    const double low = c[lo];
    std::nth_element(c.begin(), c.begin() + hi, c.end());
    return {low, c[hi]};
}

/// Area of the 2D convex hull of `points` (Andrew's monotone chain; a dozen lines, so no
/// geometry library is pulled into the readers for it).
double hullArea(std::vector<std::array<double, 2>> points) {
    if (points.size() < 3) return 0;
    std::sort(points.begin(), points.end());
    const auto cross = [](const auto& o, const auto& a, const auto& b) {
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
    std::vector<std::array<double, 2>> hull(2 * points.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < points.size(); hull[k++] = points[i++])
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0; hull[k++] = points[i])
        while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    double area = 0;
    for (std::size_t i = 0; i + 1 < k; ++i) area += hull[i][0] * hull[i + 1][1] - hull[i + 1][0] * hull[i][1];
    return 0.5 * std::abs(area);
}

/// Hull areas, across `axis`, of the vertices within kFootSlab of the extent from each end: two
/// feet flat on the floor span a foot's length by the stance, far more than the crown of the
/// head (or hands held up, or a toe when standing on one foot, which is when it fails).
std::pair<double, double> endFootprints(const Mesh& mesh, int axis, double lo, double hi) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    std::vector<std::array<double, 2>> low, high;
    const double slab = kFootSlab * (hi - lo);
    for (const Vec3f& p : mesh.positions) {
        if (p[axis] <= lo + slab) low.push_back({p[u], p[v]});
        if (p[axis] >= hi - slab) high.push_back({p[u], p[v]});
    }
    return {hullArea(std::move(low)), hullArea(std::move(high))};
}

} // namespace

double extentAlong(const Mesh& mesh, UpAxis up) {
    if (mesh.positions.empty()) throw MeshIoError("no vertices, so no extent");
    const auto [lo, hi] = robustRange(mesh, axisIndex(up));
    return hi - lo;
}

UpAxis guessUpAxis(const Mesh& mesh, std::string* reason, bool* confident) {
    if (mesh.positions.empty()) throw MeshIoError("no vertices, so no up axis to guess");
    const Samples s = samplesOf(mesh);
    std::array<double, 3> sum{}, sumSq{};
    double total = 0;
    for (std::size_t i = 0; i < s.at.size(); ++i) {
        total += s.weight[i];
        for (int a = 0; a < 3; ++a)
            sum[a] += s.weight[i] * s.at[i][a], sumSq[a] += s.weight[i] * s.at[i][a] * s.at[i][a];
    }
    if (!(total > 0)) throw MeshIoError("the surface has no area, so no up axis to guess");
    std::array<double, 3> sd{};
    for (int a = 0; a < 3; ++a) {
        const double mean = sum[a] / total;
        sd[a] = std::sqrt(std::max(0.0, sumSq[a] / total - mean * mean));
    }
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return sd[a] > sd[b]; });
    const int axis = order[0];
    const double spreadRatio = sd[order[1]] > 0 ? sd[axis] / sd[order[1]] : INFINITY;

    const auto [lo, hi] = robustRange(mesh, axis);
    if (!(hi > lo)) throw MeshIoError("the body has no extent along its longest axis");
    double inner = 0, innerSum = 0;
    for (std::size_t i = 0; i < s.at.size(); ++i) {
        const double t = (s.at[i][axis] - lo) / (hi - lo);
        if (t > kEndSlab && t < 1 - kEndSlab) inner += s.weight[i], innerSum += s.weight[i] * t;
    }
    const double centre = inner > 0 ? innerSum / inner : 0.5;
    const auto [lowFoot, highFoot] = endFootprints(mesh, axis, lo, hi);
    const bool byFeet = lowFoot >= kFootRatio * highFoot || highFoot >= kFootRatio * lowFoot;
    const bool positive = byFeet ? lowFoot > highFoot : centre >= 0.5;
    static constexpr UpAxis kPositive[3] = {UpAxis::X, UpAxis::Y, UpAxis::Z},
                            kNegative[3] = {UpAxis::NegX, UpAxis::NegY, UpAxis::NegZ};
    const UpAxis up = positive ? kPositive[axis] : kNegative[axis];
    const bool byCentre = std::abs(centre - 0.5) >= kCentroidMargin;
    const bool cuesDisagree = byFeet && byCentre && (lowFoot > highFoot) != (centre >= 0.5);
    const bool sure = spreadRatio >= kAxisMargin && (byFeet || byCentre) && !cuesDisagree;
    if (confident) *confident = sure;
    if (reason) {
        static constexpr const char* kNames[3] = {"x", "y", "z"};
        const double feetRatio = std::max(lowFoot, highFoot) / std::max(1e-30, std::min(lowFoot, highFoot));
        *reason = fmt::format(
            "guessed {}: the surface spreads most along {} (area-weighted SD {:.3g}, {:.2f}x that along {}); {}{}",
            upAxisName(up), kNames[axis], sd[axis], spreadRatio, kNames[order[1]],
            byFeet ? fmt::format("the feet's end: its footprint is {:.1f}x the other end's{}", feetRatio,
                                 cuesDisagree ? fmt::format(", though the surface's centre lies {:.1f}% of the way "
                                                            "up from there",
                                                            100 * (positive ? centre : 1 - centre))
                                              : std::string())
                   : fmt::format("the ends' footprints are alike ({:.2f}x), and the surface's centre lies {:.1f}% "
                                 "of the way up from the feet",
                                 feetRatio, 100 * (positive ? centre : 1 - centre)),
            sure ? "" : "; thin margins: declare up if the body is not standing");
    }
    return up;
}

LengthUnit guessLengthUnit(double extent, const std::string& path, std::string* reason) {
    std::string tried;
    for (LengthUnit unit : {LengthUnit::Millimetre, LengthUnit::Centimetre, LengthUnit::Decimetre, LengthUnit::Metre}) {
        const double stature = extent * metresPer(unit);
        if (stature >= kMinStature && stature <= kMaxStature) {
            if (reason)
                *reason = fmt::format("guessed: the body is {:.4g} file units tall, {:.3g} m in {}", extent, stature,
                                      lengthUnitName(unit));
            return unit;
        }
        tried += fmt::format("{}{:.3g} m in {}", tried.empty() ? "" : ", ", stature, lengthUnitName(unit));
    }
    throw MeshIoError(
        fmt::format("{}: cannot guess the length unit: the body is {:.4g} file units tall ({}), none a stature of "
                    "{}-{} m; declare units",
                    path, extent, tried, kMinStature, kMaxStature));
}

} // namespace soma::io
