#include "nodes/lines/centerlines.h"

#include "vdb/fast_marching.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

namespace soma::lines {

using openvdb::Coord;
using openvdb::Vec3d;

double Centerline::length() const {
    double l = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i) l += (points[i] - points[i - 1]).length();
    return l;
}

namespace {

float largestValue(const openvdb::FloatGrid& grid) {
    float top = 0.f;
    for (auto it = grid.cbeginValueOn(); it; ++it) top = std::max(top, *it);
    return top;
}

/// Connected regions of candidate voxels with continuous direction (flood fill, 26 neighbours).
std::vector<std::vector<Coord>> directionRegions(const openvdb::FloatGrid& vesselness,
                                                 const openvdb::Vec3SGrid& direction, float minVesselness,
                                                 double minCos) {
    auto vacc = vesselness.getConstAccessor();
    auto dacc = direction.getConstAccessor();
    openvdb::BoolGrid visited(false);
    auto visit = visited.getAccessor();
    std::vector<std::vector<Coord>> regions;
    for (auto it = vesselness.cbeginValueOn(); it; ++it) {
        if (*it < minVesselness || visit.getValue(it.getCoord())) continue;
        std::vector<Coord> region;
        std::deque<Coord> queue{it.getCoord()};
        visit.setValue(it.getCoord(), true);
        while (!queue.empty()) {
            const Coord c = queue.front();
            queue.pop_front();
            region.push_back(c);
            const openvdb::Vec3s dc = dacc.getValue(c);
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dz = -1; dz <= 1; ++dz) {
                        const Coord n = c.offsetBy(dx, dy, dz);
                        if (visit.getValue(n) || !vacc.isValueOn(n) || vacc.getValue(n) < minVesselness) continue;
                        if (std::abs(double(dc.dot(dacc.getValue(n)))) < minCos)
                            continue; // direction breaks: another tube
                        visit.setValue(n, true);
                        queue.push_back(n);
                    }
        }
        regions.push_back(std::move(region));
    }
    return regions;
}

/// Unit speed on the region's voxels only: arrival times inside it are geodesic distances.
openvdb::FloatGrid::Ptr regionDomain(const std::vector<Coord>& region, const openvdb::math::Transform& xform) {
    auto domain = openvdb::FloatGrid::create(0.f);
    domain->setTransform(xform.copy());
    auto acc = domain->getAccessor();
    for (const Coord& c : region) acc.setValue(c, 1.f);
    return domain;
}

/// The region voxel farthest (geodesically) from `from`, and the arrival times of that march.
std::pair<Coord, openvdb::FloatGrid::Ptr> farthestVoxel(const openvdb::FloatGrid& domain,
                                                        const std::vector<Coord>& region, const Coord& from,
                                                        openvdb::util::NullInterrupter* interrupter) {
    vdb::FastMarchingSeeds seeds;
    seeds.points = {domain.transform().indexToWorld(from)};
    vdb::FastMarchingSettings s;
    s.order = vdb::FastMarchingOrder::First;
    s.seedRadiusVoxels = 1.0;
    auto time = vdb::fastMarching(domain, seeds, s, interrupter);
    auto tacc = time->getConstAccessor();
    Coord far = from;
    float farTime = -1.f;
    for (const Coord& c : region) {
        const float t = tacc.getValue(c);
        if (std::isfinite(t) && t > farTime) farTime = t, far = c;
    }
    return {far, time};
}

/// Sub-voxel position of the vesselness ridge at `c`: a parabola per axis, keeping only the
/// shift across the tube (along it the ridge is flat and the parabola means nothing).
Vec3d refineAcrossTube(const openvdb::FloatGrid& vesselness, const openvdb::Vec3SGrid& direction, const Coord& c) {
    auto acc = vesselness.getConstAccessor();
    const double v0 = acc.getValue(c);
    Vec3d shift(0.0);
    for (int axis = 0; axis < 3; ++axis) {
        Coord lo = c, hi = c;
        lo[axis] -= 1;
        hi[axis] += 1;
        const double vm = acc.getValue(lo), vp = acc.getValue(hi), curvature = vm - 2.0 * v0 + vp;
        if (curvature < 0.0) shift[axis] = std::clamp(0.5 * (vm - vp) / curvature, -0.5, 0.5);
    }
    const Vec3d along = Vec3d(direction.tree().getValue(c)).unitSafe();
    shift -= along * shift.dot(along);
    return vesselness.transform().indexToWorld(c.asVec3d() + shift);
}

/// The most tube-like voxel of the slab of the region within `slab` (m of arrival time) of its far end.
Coord endOfSlab(const std::vector<Coord>& region, const openvdb::FloatGrid& timeFromOtherEnd,
                const openvdb::FloatGrid& vesselness, double slab) {
    auto tacc = timeFromOtherEnd.getConstAccessor();
    auto vacc = vesselness.getConstAccessor();
    float farTime = 0.f;
    for (const Coord& c : region) {
        const float t = tacc.getValue(c);
        if (std::isfinite(t)) farTime = std::max(farTime, t);
    }
    Coord best = region.front();
    float bestV = -1.f;
    for (const Coord& c : region) {
        const float t = tacc.getValue(c);
        if (!std::isfinite(t) || t < farTime - slab) continue;
        if (vacc.getValue(c) > bestV) bestV = vacc.getValue(c), best = c;
    }
    return best;
}

struct RegionEnds {
    Vec3d a, b;
};

/// Step 3 of the procedure: the ends of the region's geodesic diameter, moved onto its ridge.
RegionEnds regionEnds(const std::vector<Coord>& region, const openvdb::FloatGrid& vesselness,
                      const openvdb::Vec3SGrid& direction, const CenterlineSettings& settings,
                      openvdb::util::NullInterrupter* interrupter) {
    auto domain = regionDomain(region, vesselness.transform());
    const Coord first = farthestVoxel(*domain, region, region.front(), interrupter).first;
    auto [second, fromFirst] = farthestVoxel(*domain, region, first, interrupter);
    auto fromSecond = farthestVoxel(*domain, region, second, interrupter).second;
    const double slab = settings.endSlabVoxels * vesselness.voxelSize()[0];
    const Coord endA = endOfSlab(region, *fromSecond, vesselness, slab); // near `first`
    const Coord endB = endOfSlab(region, *fromFirst, vesselness, slab);  // near `second`
    return {refineAcrossTube(vesselness, direction, endA), refineAcrossTube(vesselness, direction, endB)};
}

openvdb::FloatGrid::Ptr centerlineSpeed(const openvdb::FloatGrid& vesselness, float top, const CenterlineSettings& s) {
    openvdb::FloatGrid::Ptr speed = vesselness.deepCopy();
    for (auto it = speed->beginValueOn(); it; ++it) {
        const double v = std::clamp(double(*it) / top, 0.0, 1.0);
        it.setValue(static_cast<float>(s.speedFloor + (1.0 - s.speedFloor) * std::pow(v, s.speedPower)));
    }
    return speed;
}

/// Steepest descent on the voxels of T (26 neighbours) from `target` to `seed`: T falls strictly
/// along it, so it cannot stall where the sub-voxel descent does (on the bodies it stalled on
/// most lines, two or three voxels from the target, where T is flat across low-speed voxels).
std::vector<Vec3d> voxelDescent(const openvdb::FloatGrid& time, const Vec3d& target, const Vec3d& seed) {
    const auto& xform = time.transform();
    auto acc = time.getConstAccessor();
    Coord c = xform.worldToIndexCellCentered(target);
    const Coord goal = xform.worldToIndexCellCentered(seed);
    std::vector<Vec3d> out{target};
    for (std::size_t step = 0; step < 1000000; ++step) {
        if ((c - goal).asVec3d().length() <= 1.75) break; // a 26-neighbour of the seed's voxel
        float best = acc.getValue(c);
        Coord next = c;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const Coord n = c.offsetBy(dx, dy, dz);
                    const float t = acc.getValue(n);
                    if (acc.isValueOn(n) && t < best) best = t, next = n;
                }
        if (next == c) break;
        c = next;
        out.push_back(xform.indexToWorld(c));
    }
    out.push_back(seed);
    return out;
}

Centerline traceLine(const openvdb::FloatGrid& speed, const openvdb::FloatGrid& vesselness, const RegionEnds& ends,
                     openvdb::util::NullInterrupter* interrupter) {
    vdb::FastMarchingSeeds seeds;
    seeds.points = {ends.a};
    vdb::FastMarchingSettings s;
    s.stopPoints = {ends.b};
    // An exact start over a wider ball would divide each voxel's distance by its own speed: where
    // the speed drops across the ball (a tube's tip) T stops falling toward the seed and the
    // descent stalls short of it.
    s.seedRadiusVoxels = 1.0;
    auto time = vdb::fastMarching(speed, seeds, s, interrupter);
    vdb::MinimalPath path = vdb::minimalPath(*time, ends.b, {ends.a});
    Centerline line;
    if (!path.reachedSeed) path.points = voxelDescent(*time, ends.b, ends.a);
    line.complete = (path.points.back() - ends.a).length() < 2.0 * speed.voxelSize()[0];
    line.points = vdb::resamplePolyline(path.points, speed.voxelSize()[0]);
    std::reverse(line.points.begin(), line.points.end());
    auto vacc = vesselness.getConstAccessor();
    for (const Vec3d& p : line.points)
        line.vesselness.push_back(vacc.getValue(vesselness.transform().worldToIndexCellCentered(p)));
    return line;
}

/// Drops the line's leading and trailing nodes whose vesselness is below `fraction` of its
/// median: a tube's tip is a blob, not a line, and there the minimal path wanders off the axis.
void trimTips(Centerline& line, double fraction) {
    if (line.points.size() < 3 || fraction <= 0.0) return;
    std::vector<double> sorted = line.vesselness;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double floor = fraction * sorted[sorted.size() / 2];
    std::size_t first = 0, last = line.points.size();
    while (first < last && line.vesselness[first] < floor) ++first;
    while (last > first && line.vesselness[last - 1] < floor) --last;
    line.points.assign(line.points.begin() + first, line.points.begin() + last);
    line.vesselness.assign(line.vesselness.begin() + first, line.vesselness.begin() + last);
}

} // namespace

std::vector<Centerline> extractCenterlines(const openvdb::FloatGrid& vesselness, const openvdb::Vec3SGrid& direction,
                                           const CenterlineSettings& settings,
                                           openvdb::util::NullInterrupter* interrupter) {
    if (vesselness.transform() != direction.transform())
        throw std::invalid_argument("centerlines: the vesselness and direction grids have different transforms");
    const float top = largestValue(vesselness);
    if (!(top > 0.f)) throw std::invalid_argument("centerlines: the vesselness map is 0 everywhere: no tube to follow");
    const double minCos = std::cos(settings.maxAngleDeg * M_PI / 180.0);
    std::vector<std::vector<Coord>> regions =
        directionRegions(vesselness, direction, float(settings.threshold * top), minCos);
    openvdb::FloatGrid::Ptr speed = centerlineSpeed(vesselness, top, settings);
    std::vector<Centerline> lines;
    for (std::size_t r = 0; r < regions.size(); ++r) {
        if (regions[r].size() < settings.minRegionVoxels) continue;
        if (interrupter && interrupter->wasInterrupted(int(100.0 * r / regions.size()))) throw vdb::Interrupted();
        const RegionEnds ends = regionEnds(regions[r], vesselness, direction, settings, interrupter);
        Centerline line = traceLine(*speed, vesselness, ends, interrupter);
        line.regionVoxels = regions[r].size();
        trimTips(line, settings.tipFraction);
        if (line.points.size() >= 2 && line.length() >= settings.minLength) lines.push_back(std::move(line));
    }
    std::sort(lines.begin(), lines.end(),
              [](const Centerline& x, const Centerline& y) { return x.length() > y.length(); });
    return lines;
}

} // namespace soma::lines
