#include "nodes/remesh/fidelity.h"

#include "geometry/mesh_topology.h"
#include "geometry/mesh_geometry.h"
#include "geometry/point_index.h"
#include "geometry/surface_distance.h"
#include "nodes/remesh/cgal_tools.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace soma::remesh {
namespace {

/// The scan's boundary loops: their vertices, and each one's radius (largest distance of its
/// vertices from their centroid).
struct Holes {
    std::vector<io::Vec3f> rim;   ///< boundary vertices
    std::vector<double> radiusOf; ///< per rim vertex: its loop's radius, m
    std::size_t loops = 0;
    double largestRadius = 0;
};

std::uint32_t findRoot(std::vector<std::uint32_t>& parent, std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
}

Holes scanHoles(const io::Mesh& scan) {
    Holes holes;
    if (scan.triangles.empty()) return holes;
    const geometry::EdgeUses uses = geometry::countEdgeUses(scan.triangles);
    std::vector<std::uint32_t> parent(scan.positions.size());
    std::iota(parent.begin(), parent.end(), 0u);
    std::vector<char> onRim(scan.positions.size(), 0);
    for (const auto& [key, count] : uses) {
        if (count != 1) continue;
        const auto a = std::uint32_t(key >> 32), b = std::uint32_t(key & 0xffffffffu);
        onRim[a] = onRim[b] = 1;
        parent[findRoot(parent, a)] = findRoot(parent, b);
    }
    std::vector<std::uint32_t> loopOf(scan.positions.size(), UINT32_MAX);
    std::vector<std::array<double, 4>> sums; // x, y, z, count per loop
    for (std::uint32_t v = 0; v < onRim.size(); ++v) {
        if (!onRim[v]) continue;
        const std::uint32_t r = findRoot(parent, v);
        if (loopOf[r] == UINT32_MAX) loopOf[r] = std::uint32_t(sums.size()), sums.push_back({0, 0, 0, 0});
        loopOf[v] = loopOf[r];
        auto& s = sums[loopOf[v]];
        for (int k = 0; k < 3; ++k) s[k] += scan.positions[v][k];
        s[3] += 1;
    }
    std::vector<double> radius(sums.size(), 0);
    for (std::uint32_t v = 0; v < onRim.size(); ++v) {
        if (!onRim[v]) continue;
        const auto& s = sums[loopOf[v]];
        double d2 = 0;
        for (int k = 0; k < 3; ++k) d2 += std::pow(scan.positions[v][k] - s[k] / s[3], 2);
        radius[loopOf[v]] = std::max(radius[loopOf[v]], std::sqrt(d2));
    }
    for (std::uint32_t v = 0; v < onRim.size(); ++v)
        if (onRim[v]) holes.rim.push_back(scan.positions[v]), holes.radiusOf.push_back(radius[loopOf[v]]);
    holes.loops = sums.size();
    holes.largestRadius = radius.empty() ? 0 : *std::max_element(radius.begin(), radius.end());
    return holes;
}

} // namespace

DistanceStats summarizeDistances(std::vector<double> d, const std::vector<double>& weights) {
    DistanceStats s;
    s.count = d.size();
    if (d.empty()) return s;
    std::vector<std::size_t> order(d.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return d[i] < d[j]; });
    s.mean = std::accumulate(d.begin(), d.end(), 0.0) / double(d.size());
    s.p95 = d[order[std::min(d.size() - 1, std::size_t(std::ceil(0.95 * double(d.size()))) - 1)]];
    s.max = d[order.back()];
    const double total = weights.empty() ? double(d.size()) : std::accumulate(weights.begin(), weights.end(), 0.0);
    auto weight = [&](std::size_t i) { return weights.empty() ? 1.0 : weights[i]; };
    double below = 0, sum = 0;
    bool reached = false;
    for (std::size_t i : order) {
        sum += weight(i) * d[i];
        below += weight(i);
        if (!reached && below >= 0.95 * total) s.areaP95 = d[i], reached = true;
    }
    if (!reached) s.areaP95 = s.max; // rounding of the running sum
    s.areaMean = total > 0 ? sum / total : s.mean;
    return s;
}

RemeshQuality assessFidelity(const io::Mesh& surface, const std::vector<double>& surfaceToScan, const io::Mesh& scan,
                             const FidelityOptions& o) {
    RemeshQuality q;
    const Holes holes = scanHoles(scan);
    q.holes = holes.loops, q.largestHoleDiameter = 2 * holes.largestRadius;

    // Fill patches: fill vertices (beyond the support distance) joined by surface edges. Each
    // patch may reach as far as the largest hole whose rim is nearest to one of its vertices: a
    // fill over the soles has vertices by the soles' rim, even if a pinhole is nearer its middle.
    const std::size_t n = surface.positions.size();
    const auto isFill = [&](std::uint32_t v) { return surfaceToScan[v] > o.supportDistance; };
    std::vector<std::uint32_t> patch(n);
    std::iota(patch.begin(), patch.end(), 0u);
    for (const io::Triangle& t : surface.triangles)
        for (int k = 0; k < 3; ++k)
            if (isFill(t[k]) && isFill(t[(k + 1) % 3])) patch[findRoot(patch, t[k])] = findRoot(patch, t[(k + 1) % 3]);
    const geometry::PointIndex rimIndex(holes.rim);
    std::vector<double> patchHoleRadius(n, 0);
    for (std::uint32_t v = 0; v < n; ++v) {
        q.maxFillDistance = std::max(q.maxFillDistance, surfaceToScan[v]);
        if (!isFill(v) || rimIndex.size() == 0) continue;
        std::uint32_t id;
        float d2;
        rimIndex.nearest(surface.positions[v], 1, &id, &d2);
        double& r = patchHoleRadius[findRoot(patch, v)];
        r = std::max(r, holes.radiusOf[id]);
    }
    std::size_t beyond = 0, worst = SIZE_MAX;
    double worstExcess = 0, worstReach = 0, worstHole = 0;
    for (std::uint32_t v = 0; v < n; ++v) {
        if (!isFill(v)) continue;
        const double holeRadius = patchHoleRadius[findRoot(patch, v)];
        const double reach = std::min(o.maxFillDistance, o.fillReach * holeRadius + o.slack);
        if (surfaceToScan[v] > reach) {
            ++beyond;
            if (surfaceToScan[v] - reach > worstExcess)
                worstExcess = surfaceToScan[v] - reach, worst = v, worstReach = reach, worstHole = 2 * holeRadius;
        }
    }
    if (beyond) {
        const io::Vec3f& p = surface.positions[worst];
        throw RemeshError(
            fmt::format("{} vertices of the surface lie beyond the reach of any hole of the scan, up to {:.0f} mm from "
                        "it at ({:.3f}, {:.3f}, "
                        "{:.3f}) m, where {} and a fill may reach {:.0f} mm: surface the scan does not hold (a balloon "
                        "from normals that "
                        "disagree, or a blob in a gap); see clean.report's orientation step, or try remesh.vdb",
                        beyond, 1e3 * surfaceToScan[worst], p[0], p[1], p[2],
                        worstHole > 0 ? fmt::format("the nearest hole is {:.0f} mm across", 1e3 * worstHole)
                                      : std::string("the scan has no hole"),
                        1e3 * worstReach));
    }

    // Distances both ways, area-weighted like surface_quality.h.
    const std::vector<double> surfaceArea = geometry::vertexAreas(surface);
    std::vector<double> measured, measuredArea;
    for (std::size_t v = 0; v < surfaceToScan.size(); ++v)
        if (surfaceToScan[v] <= o.supportDistance)
            measured.push_back(surfaceToScan[v]), measuredArea.push_back(surfaceArea[v]);
    q.surfaceToSkin = summarizeDistances(measured, measuredArea);
    const geometry::SurfaceDistance toSurface(surface, 10);
    q.skinToSurface = summarizeDistances(toSurface.distances(scan.positions),
                                         scan.triangles.empty() ? std::vector<double>{} : geometry::vertexAreas(scan));

    // Fill area: triangles without a measured vertex, by patch.
    std::vector<double> patchArea(n, 0);
    for (const io::Triangle& t : surface.triangles) {
        if (!isFill(t[0]) || !isFill(t[1]) || !isFill(t[2])) continue;
        const double a = geometry::triangleArea(surface, t);
        q.fillArea += a, patchArea[findRoot(patch, t[0])] += a;
    }
    q.largestFillArea = patchArea.empty() ? 0 : *std::max_element(patchArea.begin(), patchArea.end());
    return q;
}

} // namespace soma::remesh
