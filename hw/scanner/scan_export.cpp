#include "hw/scanner/scan_export.h"
#include "geometry/half_edge_mesh.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace soma::hw {
namespace {

using io::Vec3f;

double distance2(const Vec3f& a, const Vec3f& b) {
    const double x = double(a[0]) - b[0], y = double(a[1]) - b[1], z = double(a[2]) - b[2];
    return x * x + y * y + z * z;
}

/// `n` surface points drawn by area (triangle centroids).
std::vector<Vec3f> drawSurfacePoints(const io::Mesh& m, int n, std::mt19937_64& rng) {
    std::vector<double> cumulative(m.triangles.size());
    double total = 0;
    for (std::size_t i = 0; i < m.triangles.size(); ++i) cumulative[i] = total += io::triangleArea(m, m.triangles[i]);
    std::uniform_real_distribution<double> u(0, total);
    std::vector<Vec3f> points;
    for (int k = 0; k < n; ++k) {
        const std::size_t i = std::lower_bound(cumulative.begin(), cumulative.end(), u(rng)) - cumulative.begin();
        points.push_back(io::triangleCentroid(m, m.triangles[std::min(i, m.triangles.size() - 1)]));
    }
    return points;
}

} // namespace

ExportedScan exportScan(const io::Mesh& source, const ExportDefects& d, std::uint64_t seed) {
    io::Mesh decimated;
    if (d.vertices > 0 && d.vertices < source.vertexCount()) {
        geometry::DecimateOptions o;
        o.targetVertices = d.vertices;
        decimated = geometry::decimate(source, o);
    }
    const io::Mesh& surface = decimated.positions.empty() ? source : decimated;
    std::mt19937_64 rng(seed);
    ExportedScan out;
    const std::size_t nt = surface.triangles.size();
    std::vector<Vec3f> centre(nt);
    for (std::size_t i = 0; i < nt; ++i) centre[i] = io::triangleCentroid(surface, surface.triangles[i]);
    // Holes: triangles whose centroid lies within a hole's radius of its centre go.
    std::vector<char> keep(nt, 1);
    if (d.keepFrom > 0 || d.keepTo < 1) {
        float lo = INFINITY, hi = -INFINITY;
        for (const Vec3f& p : surface.positions) lo = std::min(lo, p[2]), hi = std::max(hi, p[2]);
        for (std::size_t i = 0; i < nt; ++i) {
            const double f = (centre[i][2] - lo) / (hi - lo);
            keep[i] = f >= d.keepFrom && f <= d.keepTo;
        }
    }
    const std::vector<Vec3f> holeCentres = drawSurfacePoints(surface, d.holes, rng);
    std::uniform_real_distribution<double> logRadius(std::log(d.holeRadiusMin),
                                                     std::log(std::max(d.holeRadiusMin, d.holeRadiusMax)));
    for (const Vec3f& c : holeCentres) {
        const double r = std::exp(logRadius(rng));
        out.largestHoleRadius = std::max(out.largestHoleRadius, r);
        for (std::size_t i = 0; i < nt; ++i)
            if (keep[i] && distance2(centre[i], c) <= r * r) keep[i] = 0;
    }
    // Patches: each kept triangle joins its nearest seed; every patch gets its own vertices.
    const int patches = std::max(1, d.patches);
    const std::vector<Vec3f> seeds = drawSurfacePoints(surface, patches, rng);
    std::vector<int> patchOf(nt, 0);
    for (std::size_t i = 0; i < nt; ++i) {
        double best = INFINITY;
        for (int p = 0; p < patches; ++p)
            if (const double d2 = distance2(centre[i], seeds[p]); d2 < best) best = d2, patchOf[i] = p;
    }
    if (d.seamGaps) { // a triangle with a vertex that another patch's triangle uses lies on a seam
        std::vector<int> owner(surface.positions.size(), -1);
        std::vector<char> seam(surface.positions.size(), 0);
        for (std::size_t i = 0; i < nt; ++i)
            for (std::uint32_t v : surface.triangles[i]) {
                if (owner[v] >= 0 && owner[v] != patchOf[i]) seam[v] = 1;
                owner[v] = patchOf[i];
            }
        for (std::size_t i = 0; i < nt; ++i)
            for (std::uint32_t v : surface.triangles[i]) keep[i] = keep[i] && !seam[v];
    }
    std::vector<int> order(patches);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<char> flipped(patches, 0);
    std::size_t flips = d.flippedShare > 0 ? std::max<std::size_t>(1, std::size_t(d.flippedShare * patches)) : 0;
    for (std::size_t k = 0; k < std::min<std::size_t>(flips, order.size()); ++k) flipped[order[k]] = 1;
    out.flippedPatches = std::min<std::size_t>(flips, order.size());

    const bool normals = d.keepNormals && surface.normals.size() == surface.positions.size();
    std::vector<std::vector<std::size_t>> members(patches);
    for (std::size_t i = 0; i < nt; ++i)
        if (keep[i]) members[patchOf[i]].push_back(i);
    // Each patch its own copy of every vertex: a copy made before the patch began is another's.
    std::vector<std::uint32_t> remap(surface.positions.size(), UINT32_MAX);
    for (int p = 0; p < patches; ++p) {
        const std::uint32_t first = std::uint32_t(out.mesh.positions.size());
        for (std::size_t i : members[p]) {
            io::Triangle t = surface.triangles[i];
            for (std::uint32_t& v : t) {
                if (remap[v] == UINT32_MAX || remap[v] < first) {
                    remap[v] = std::uint32_t(out.mesh.positions.size());
                    out.mesh.positions.push_back(surface.positions[v]);
                    if (normals) {
                        Vec3f n = surface.normals[v];
                        if (flipped[p]) n = {-n[0], -n[1], -n[2]};
                        out.mesh.normals.push_back(n);
                    }
                }
                v = remap[v];
            }
            if (flipped[p]) std::swap(t[1], t[2]);
            out.mesh.triangles.push_back(t);
        }
    }
    return out;
}

io::Mesh toFileFrame(io::Mesh mesh, io::UpAxis up, io::LengthUnit units) {
    const double scale = 1.0 / io::metresPer(units);
    for (Vec3f& p : mesh.positions) {
        p = io::turnZToUp(p, up);
        for (float& c : p) c = static_cast<float>(c * scale);
    }
    for (Vec3f& n : mesh.normals) n = io::turnZToUp(n, up);
    return mesh;
}

} // namespace soma::hw
