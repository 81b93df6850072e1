#include "nodes/cass/cass.h"

#include "geometry/vec3.h"
#include "vdb/area_projection.h"
#include "vdb/filter.h"

#include <Eigen/Dense>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soma::cass {

namespace {

using openvdb::Coord;
using openvdb::FloatGrid;
using openvdb::Vec3d;

struct Candidate {
    Coord ijk;
    int scale = 0; ///< index into the stack, -1 for the JMAPT
    double value = 0.0;
};

FloatGrid::ConstPtr smoothed(const FloatGrid::ConstPtr& grid, int width) {
    if (width <= 0) return grid;
    return vdb::filterGrid(*grid, vdb::FilterKind::Gaussian, width, 1);
}

/// Local maxima of grids[s] at or above the threshold over 3^3 voxels and, for a stack, the
/// neighbouring scales too. Ties are broken by order (strict against earlier neighbours), so a
/// flat top gives one maximum, not a plateau of them.
std::vector<Candidate> maximaAt(const std::vector<FloatGrid::ConstPtr>& grids, int s, double threshold,
                                bool acrossScales) {
    std::vector<Candidate> out;
    std::vector<FloatGrid::ConstAccessor> acc;
    const int lo = acrossScales ? std::max(0, s - 1) : s,
              hi = acrossScales ? std::min<int>(grids.size() - 1, s + 1) : s;
    for (int t = lo; t <= hi; ++t) acc.push_back(grids[t]->getConstAccessor());
    for (auto it = grids[s]->cbeginValueOn(); it; ++it) {
        const double v = *it;
        if (v < threshold) continue;
        const Coord c = it.getCoord();
        bool isMax = true;
        for (int t = lo; t <= hi && isMax; ++t)
            for (int dx = -1; dx <= 1 && isMax; ++dx)
                for (int dy = -1; dy <= 1 && isMax; ++dy)
                    for (int dz = -1; dz <= 1 && isMax; ++dz) {
                        if (t == s && dx == 0 && dy == 0 && dz == 0) continue;
                        const double n = acc[t - lo].getValue(c.offsetBy(dx, dy, dz));
                        const bool earlier =
                            t < s || (t == s && (dx < 0 || (dx == 0 && (dy < 0 || (dy == 0 && dz < 0)))));
                        if (n > v || (earlier && n == v)) isMax = false;
                    }
        if (isMax) out.push_back({c, s, v});
    }
    return out;
}

/// Offset of a parabola's vertex through (-1, a), (0, b), (1, c), clamped to half a voxel.
double parabolaOffset(double a, double b, double c) {
    const double d = a - 2 * b + c;
    return d < 0.0 ? std::clamp(0.5 * (a - c) / d, -0.5, 0.5) : 0.0;
}

Vec3d refine(const FloatGrid& grid, const Coord& c) {
    auto acc = grid.getConstAccessor();
    const double b = acc.getValue(c);
    Vec3d offset;
    for (int axis = 0; axis < 3; ++axis) {
        Coord lo = c, hi = c;
        --lo[axis];
        ++hi[axis];
        offset[axis] = parabolaOffset(acc.getValue(lo), b, acc.getValue(hi));
    }
    return grid.transform().indexToWorld(c.asVec3d() + offset);
}

/// Westin's shape measures of the value-weighted second moments of `grid` in a ball.
void inertiaShape(const FloatGrid& grid, const Vec3d& centre, double radius, CassPoint& p) {
    const double h = grid.voxelSize()[0];
    const Vec3d ci = grid.transform().worldToIndex(centre);
    const int r = std::max(1, static_cast<int>(std::ceil(radius / h)));
    auto acc = grid.getConstAccessor();
    double w = 0.0;
    Eigen::Vector3d m1 = Eigen::Vector3d::Zero();
    Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();
    const Coord base = Coord::round(ci);
    for (int i = -r; i <= r; ++i)
        for (int j = -r; j <= r; ++j)
            for (int k = -r; k <= r; ++k) {
                const Coord c = base.offsetBy(i, j, k);
                const Vec3d d = (c.asVec3d() - ci) * h;
                if (d.length() > radius) continue;
                const double v = acc.getValue(c);
                if (!(v > 0.0)) continue;
                const Eigen::Vector3d x = geometry::toEigen(d);
                w += v;
                m1 += v * x;
                m2 += v * x * x.transpose();
            }
    if (!(w > 0.0)) return;
    const Eigen::Vector3d mean = m1 / w;
    const Eigen::Matrix3d cov = m2 / w - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d l = eig.eigenvalues(); // ascending
    const double l1 = std::max(l[2], 1e-30), l2 = std::max(l[1], 0.0), l3 = std::max(l[0], 0.0);
    p.sphericity = l3 / l1;
    p.elongation = (l1 - l2) / l1;
    p.flatness = (l2 - l3) / l1;
}

} // namespace

std::vector<CassPoint> extractCass(const std::vector<double>& radii, const std::vector<FloatGrid::ConstPtr>& scales,
                                   const FloatGrid::ConstPtr& jmapt, const FloatGrid::ConstPtr& smapt,
                                   const CassSettings& settings, openvdb::util::NullInterrupter* interrupter) {
    if (radii.size() != scales.size()) throw std::invalid_argument("one radius per scale grid");
    if (settings.joint ? !jmapt : scales.empty())
        throw std::invalid_argument(settings.joint ? "CASS on the JMAPT needs the jmapt grid"
                                                   : "CASS needs the MAPT scale grids");
    auto check = [&](int percent) {
        if (interrupter && interrupter->wasInterrupted(percent)) throw vdb::Interrupted();
    };

    // 1. Smoothing: the maxima of a discretised, noisy transform are otherwise voxel noise.
    std::vector<FloatGrid::ConstPtr> smooth(scales.size());
    tbb::parallel_for(std::size_t(0), scales.size(),
                      [&](std::size_t i) { smooth[i] = smoothed(scales[i], settings.smoothingVoxels); });
    const FloatGrid::ConstPtr smoothJoint = settings.joint ? smoothed(jmapt, settings.smoothingVoxels) : nullptr;
    check(30);

    // 2. Non-maxima suppression over space (and scale) and the threshold.
    std::vector<Candidate> candidates;
    if (settings.joint) {
        candidates = maximaAt({smoothJoint}, 0, settings.threshold, false);
        for (Candidate& c : candidates) c.scale = -1;
    } else {
        std::vector<std::vector<Candidate>> perScale(smooth.size());
        tbb::parallel_for(std::size_t(0), smooth.size(), [&](std::size_t s) {
            perScale[s] = maximaAt(smooth, static_cast<int>(s), settings.threshold, true);
        });
        for (auto& v : perScale) candidates.insert(candidates.end(), v.begin(), v.end());
    }
    check(60);

    // 3. Position, intensity and the bias-corrected scale of every candidate.
    std::vector<CassPoint> points;
    std::vector<int> scaleIndex;
    for (const Candidate& c : candidates) {
        CassPoint p;
        const FloatGrid& peakGrid = c.scale >= 0 ? *smooth[c.scale] : *smoothJoint;
        p.position = refine(peakGrid, c.ijk);
        p.response = c.value;
        // Intensity and profile from the raw transform: smoothing flattens the narrow spike a
        // sphere makes at its peak scale more than wider scales, which would bias the estimate.
        const FloatGrid& rawPeak = c.scale >= 0 ? *scales[c.scale] : *jmapt;
        p.intensity = rawPeak.tree().getValue(c.ijk);
        if (!scales.empty()) {
            std::vector<double> profile(scales.size());
            for (std::size_t s = 0; s < scales.size(); ++s) profile[s] = scales[s]->tree().getValue(c.ijk);
            const vdb::SymmetryScale est = vdb::estimateSymmetryScale(radii, profile, settings.kernelScale);
            p.peakScale = est.peakRadius > 0.0 ? est.peakRadius : radii[std::max(c.scale, 0)];
            p.scale = est.radius > 0.0 ? est.radius : p.peakScale;
            p.profileSphericity = est.sphericity;
        } else {
            p.peakScale = p.scale = smapt ? smapt->tree().getValue(c.ijk) : 0.0;
        }
        points.push_back(p);
        scaleIndex.push_back(c.scale);
    }

    // 4. A stronger maximum of similar scale claims everything within its radius.
    std::vector<std::size_t> order(points.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return points[a].response > points[b].response; });
    std::vector<std::size_t> kept;
    for (std::size_t i : order) {
        bool claimed = false;
        for (std::size_t k : kept) {
            const double lo = std::min(points[i].scale, points[k].scale),
                         hi = std::max(points[i].scale, points[k].scale);
            const bool similar = lo > 0.0 && hi / lo <= 1.0 + settings.similarScale;
            if (similar && (points[i].position - points[k].position).length() < points[k].scale) {
                claimed = true;
                break;
            }
        }
        if (!claimed) kept.push_back(i);
    }
    check(80);

    // 5. Shape from the inertia of the map at the point's own scale (the JMAPT mixes scales).
    std::vector<CassPoint> out;
    for (std::size_t i : kept) out.push_back(points[i]);
    tbb::parallel_for(std::size_t(0), out.size(), [&](std::size_t j) {
        const int s = scaleIndex[kept[j]];
        const FloatGrid& grid = s >= 0 ? *scales[s] : *jmapt;
        inertiaShape(grid, out[j].position, settings.neighbourhood * out[j].scale, out[j]);
    });
    check(100);
    return out;
}

} // namespace soma::cass
