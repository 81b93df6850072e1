#include "nodes/clean/surface_distance.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace soma::clean {

namespace {

using V = std::array<double, 3>;
V vec(const io::Vec3f& a) { return {a[0], a[1], a[2]}; }
V operator-(const V& a, const V& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V operator+(const V& a, const V& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V operator*(double s, const V& a) { return {s * a[0], s * a[1], s * a[2]}; }
double dot(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

V closestOnTriangle(const V& p, const V& a, const V& b, const V& c) {
    V ab = b - a, ac = c - a, ap = p - a;
    double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    V bp = p - b;
    double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
    V cp = p - c;
    double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    double denom = va + vb + vc;
    if (!(std::abs(denom) > 0)) return a; // degenerate triangle: its first corner
    double v = vb / denom, w = vc / denom;
    return a + v * ab + w * ac;
}

} // namespace

double pointTriangleDistanceSquared(const io::Vec3f& p, const io::Vec3f& a, const io::Vec3f& b, const io::Vec3f& c) {
    V q = closestOnTriangle(vec(p), vec(a), vec(b), vec(c));
    V d = vec(p) - q;
    return dot(d, d);
}

SurfaceDistance::SurfaceDistance(const io::Mesh& surface, std::size_t vertexCandidates)
    : surface_(surface), index_(surface.positions), candidates_(vertexCandidates) {
    firstTriangle_.assign(surface.vertexCount() + 1, 0);
    for (const io::Triangle& t : surface.triangles)
        for (std::uint32_t v : t) ++firstTriangle_[v + 1];
    for (std::size_t v = 0; v < surface.vertexCount(); ++v) firstTriangle_[v + 1] += firstTriangle_[v];
    vertexTriangles_.resize(firstTriangle_.back());
    std::vector<std::uint32_t> fill(firstTriangle_.begin(), firstTriangle_.end() - 1);
    for (std::uint32_t t = 0; t < surface.triangleCount(); ++t)
        for (std::uint32_t v : surface.triangles[t]) vertexTriangles_[fill[v]++] = t;
}

SurfacePoint SurfaceDistance::nearest(const io::Vec3f& query, const std::function<bool(std::uint32_t)>& accept) const {
    SurfacePoint best;
    best.distance = std::numeric_limits<double>::infinity();
    std::vector<std::uint32_t> ids(candidates_);
    std::vector<float> d2(candidates_);
    std::size_t found = index_.nearest(query, candidates_, ids.data(), d2.data());
    double bestSquared = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < found; ++i) {
        std::uint32_t v = ids[i];
        if (surface_.triangles.empty()) {
            if ((!accept || accept(v)) && d2[i] < bestSquared) bestSquared = d2[i], best.vertex = v;
            continue;
        }
        for (std::uint32_t k = firstTriangle_[v]; k < firstTriangle_[v + 1]; ++k) {
            std::uint32_t t = vertexTriangles_[k];
            if (accept && !accept(t)) continue;
            const io::Triangle& tri = surface_.triangles[t];
            double s = pointTriangleDistanceSquared(query, surface_.positions[tri[0]], surface_.positions[tri[1]],
                                                    surface_.positions[tri[2]]);
            if (s < bestSquared) bestSquared = s, best.triangle = t, best.vertex = v;
        }
    }
    if (best.vertex != UINT32_MAX) best.distance = std::sqrt(bestSquared);
    return best;
}

std::vector<double> SurfaceDistance::distances(const std::vector<io::Vec3f>& points) const {
    std::vector<double> out(points.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1024), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = distance(points[i]);
    });
    return out;
}

} // namespace soma::clean
