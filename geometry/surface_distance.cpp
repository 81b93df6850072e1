#include "geometry/surface_distance.h"
#include "geometry/proximity.h"
#include "geometry/vec3.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace soma::geometry {

double pointTriangleDistanceSquared(const io::Vec3f& p, const io::Vec3f& a, const io::Vec3f& b, const io::Vec3f& c) {
    return geometry::pointTriangleDistanceSquared(toVec3d(p), toVec3d(a), toVec3d(b), toVec3d(c));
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
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1024),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = distance(points[i]);
    });
    return out;
}

} // namespace soma::geometry
