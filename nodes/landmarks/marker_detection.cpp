// Dark-marker detection: local-tone threshold, components on the mesh, clipped-area centroids,
// merging across scanner patches, projection on the surface.
#include "nodes/landmarks/marker_detection.h"
#include "io/mesh_scalars.h"
#include "geometry/proximity.h"
#include "geometry/vec3.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace soma::landmarks {
namespace {

using P3 = std::array<double, 3>;

P3 operator-(const P3& a, const P3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
P3 operator+(const P3& a, const P3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
P3 operator*(const P3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const P3& a, const P3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
P3 cross(const P3& a, const P3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const P3& a) { return std::sqrt(dot(a, a)); }
P3 toP3(const io::Vec3f& v) { return {v[0], v[1], v[2]}; }
openvdb::Vec3d vdbVec(const P3& v) { return {v[0], v[1], v[2]}; }

struct UnionFind {
    std::vector<std::size_t> parent;
    explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t{0}); }
    std::size_t find(std::size_t v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    }
    void join(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

/// Uniform hash grid of vertex indices; keys from floor(coordinate / cell), no shifts of negatives.
class VertexGrid {
public:
    VertexGrid(const io::Mesh& mesh, const std::vector<bool>& use, double cell) : mesh_(mesh), cell_(cell) {
        for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v)
            if (use[v]) cells_[key(cellOf(toP3(mesh.positions[v])))].push_back(v);
    }
    template <typename F>
    void forEachWithin(const P3& p, double radius, F&& f) const {
        std::array<long long, 3> lo = cellOf(p - P3{radius, radius, radius}),
                                 hi = cellOf(p + P3{radius, radius, radius});
        for (long long i = lo[0]; i <= hi[0]; ++i)
            for (long long j = lo[1]; j <= hi[1]; ++j)
                for (long long k = lo[2]; k <= hi[2]; ++k) {
                    auto it = cells_.find(key({i, j, k}));
                    if (it == cells_.end()) continue;
                    for (std::uint32_t v : it->second) {
                        double d = norm(toP3(mesh_.positions[v]) - p);
                        if (d <= radius) f(v, d);
                    }
                }
    }

private:
    std::array<long long, 3> cellOf(const P3& p) const {
        return {static_cast<long long>(std::floor(p[0] / cell_)), static_cast<long long>(std::floor(p[1] / cell_)),
                static_cast<long long>(std::floor(p[2] / cell_))};
    }
    static std::uint64_t key(const std::array<long long, 3>& c) {
        // Offset into the positive range first: the scan spans far fewer than 2^20 cells per axis.
        auto u = [](long long x) { return static_cast<std::uint64_t>(x + (1LL << 20)) & 0x1FFFFFu; };
        return u(c[0]) * (std::uint64_t{1} << 42) + u(c[1]) * (std::uint64_t{1} << 21) + u(c[2]);
    }
    const io::Mesh& mesh_;
    double cell_;
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
    return v[mid];
}

/// Which vertices may carry a marker: with gray, not floor, above the floor height.
std::vector<bool> bodyVertices(const io::Mesh& scan, const MarkerParameters& mp) {
    std::vector<bool> body(scan.vertexCount(), true);
    const std::vector<float>* floor = io::vertexScalar(scan, "floor"); // the virtual scanner's floor flag
    for (std::size_t v = 0; v < scan.vertexCount(); ++v) {
        bool isFloor = floor && (*floor)[v] > 0.5f;
        body[v] = !isFloor && scan.positions[v][2] > mp.floorHeight;
    }
    return body;
}

/// Skin tone around each candidate: median gray in the annulus, leaving candidates out.
std::vector<double> localTones(const io::Mesh& scan, const std::vector<std::uint32_t>& candidates,
                               const std::vector<bool>& isCandidate, const VertexGrid& grid,
                               const MarkerParameters& mp) {
    std::vector<double> tones(candidates.size(), 0);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        std::vector<double> ring;
        grid.forEachWithin(toP3(scan.positions[candidates[i]]), mp.toneOuter, [&](std::uint32_t v, double d) {
            if (d >= mp.toneInner && !isCandidate[v]) ring.push_back(scan.gray[v]);
        });
        tones[i] = median(std::move(ring));
    }
    return tones;
}

/// One observation: a connected set of dark vertices and the triangles touching it.
struct Observation {
    std::vector<std::uint32_t> vertices, triangles;
    double tone = 0, markerGray = 0, area = 0;
    P3 centre{};
};

/// Area and area-weighted centroid of the part of a triangle where the linear gray is below iso.
void clippedMoment(const std::array<P3, 3>& x, const std::array<double, 3>& g, double iso, double& area, P3& moment) {
    std::vector<P3> poly;
    for (int i = 0; i < 3; ++i) {
        int j = (i + 1) % 3;
        bool inI = g[i] < iso, inJ = g[j] < iso;
        if (inI) poly.push_back(x[i]);
        if (inI != inJ) {
            double t = (iso - g[i]) / (g[j] - g[i]);
            poly.push_back(x[i] + (x[j] - x[i]) * t);
        }
    }
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
        double a = 0.5 * norm(cross(poly[k] - poly[0], poly[k + 1] - poly[0]));
        area += a;
        moment = moment + (poly[0] + poly[k] + poly[k + 1]) * (a / 3.0);
    }
}

std::vector<Observation> observations(const io::Mesh& scan, const std::vector<std::uint32_t>& dark,
                                      const std::vector<double>& tones) {
    std::vector<std::int64_t> slot(scan.vertexCount(), -1);
    for (std::size_t i = 0; i < dark.size(); ++i) slot[dark[i]] = static_cast<std::int64_t>(i);
    UnionFind uf(dark.size());
    for (const io::Triangle& t : scan.triangles)
        for (int e = 0; e < 3; ++e) {
            std::int64_t a = slot[t[e]], b = slot[t[(e + 1) % 3]];
            if (a >= 0 && b >= 0) uf.join(static_cast<std::size_t>(a), static_cast<std::size_t>(b));
        }
    std::unordered_map<std::size_t, std::size_t> index;
    std::vector<Observation> obs;
    std::vector<std::vector<double>> darkGrays, skinTones;
    for (std::size_t i = 0; i < dark.size(); ++i) {
        auto [it, added] = index.emplace(uf.find(i), obs.size());
        if (added) obs.emplace_back(), darkGrays.emplace_back(), skinTones.emplace_back();
        obs[it->second].vertices.push_back(dark[i]);
        darkGrays[it->second].push_back(scan.gray[dark[i]]);
        skinTones[it->second].push_back(tones[i]);
    }
    for (std::size_t o = 0; o < obs.size(); ++o)
        obs[o].markerGray = median(darkGrays[o]), obs[o].tone = median(skinTones[o]);
    for (std::uint32_t t = 0; t < scan.triangleCount(); ++t)
        for (std::uint32_t v : scan.triangles[t])
            if (slot[v] >= 0) {
                obs[index[uf.find(static_cast<std::size_t>(slot[v]))]].triangles.push_back(t);
                break;
            }
    return obs;
}

void measureObservation(const io::Mesh& scan, Observation& o) {
    // Halfway between the two gray levels: the edge crossing of a sharp dot boundary sampled
    // at two vertices lands, on average, on the boundary itself.
    double iso = 0.5 * (o.markerGray + o.tone);
    P3 moment{};
    for (std::uint32_t t : o.triangles) {
        const io::Triangle& tri = scan.triangles[t];
        std::array<P3, 3> x = {toP3(scan.positions[tri[0]]), toP3(scan.positions[tri[1]]),
                               toP3(scan.positions[tri[2]])};
        clippedMoment(x, {scan.gray[tri[0]], scan.gray[tri[1]], scan.gray[tri[2]]}, iso, o.area, moment);
    }
    o.centre = o.area > 0 ? moment * (1.0 / o.area) : toP3(scan.positions[o.vertices.front()]);
}

P3 projectOnSurface(const io::Mesh& scan, const std::vector<const Observation*>& group, const P3& p) {
    P3 best = p;
    double bestDistance = INFINITY;
    for (const Observation* o : group)
        for (std::uint32_t t : o->triangles) {
            const io::Triangle& tri = scan.triangles[t];
            openvdb::Vec3d c = geometry::closestPointOnTriangle(vdbVec(p), geometry::toVec3d(scan.positions[tri[0]]),
                                                                geometry::toVec3d(scan.positions[tri[1]]),
                                                                geometry::toVec3d(scan.positions[tri[2]]));
            P3 q = {c[0], c[1], c[2]};
            double d = norm(q - p);
            if (d < bestDistance) bestDistance = d, best = q;
        }
    return best;
}

std::vector<Marker> mergeObservations(const io::Mesh& scan, const std::vector<Observation>& obs,
                                      const MarkerParameters& mp) {
    UnionFind uf(obs.size());
    for (std::size_t i = 0; i < obs.size(); ++i)
        for (std::size_t j = i + 1; j < obs.size(); ++j)
            if (norm(obs[i].centre - obs[j].centre) < mp.mergeDistance) uf.join(i, j);
    std::unordered_map<std::size_t, std::vector<const Observation*>> groups;
    for (std::size_t i = 0; i < obs.size(); ++i) groups[uf.find(i)].push_back(&obs[i]);
    double dotArea = M_PI * 0.25 * mp.markerDiameter * mp.markerDiameter;
    std::vector<Marker> markers;
    for (auto& [root, group] : groups) {
        Marker m;
        P3 sum{};
        double weight = 0;
        for (const Observation* o : group) {
            sum = sum + o->centre * o->area, weight += o->area;
            m.area = std::max(m.area, o->area);
            m.contrast += (1 - o->markerGray / o->tone) / static_cast<double>(group.size());
            m.vertices += o->vertices.size();
        }
        m.views = group.size();
        m.position = projectOnSurface(scan, group, sum * (1.0 / weight));
        m.merged = m.area > mp.maxAreaFraction * dotArea;
        markers.push_back(m);
    }
    // Deterministic order whatever the hash map did: top to bottom, then left to right.
    std::sort(markers.begin(), markers.end(), [](const Marker& a, const Marker& b) {
        return a.position[2] != b.position[2] ? a.position[2] > b.position[2] : a.position[0] > b.position[0];
    });
    return markers;
}

} // namespace

MarkerDetection detectMarkers(const io::Mesh& scan, const MarkerParameters& mp) {
    if (scan.gray.size() != scan.vertexCount() || scan.vertexCount() == 0)
        throw std::invalid_argument("marker detection needs a scan with gray levels (this mesh has none)");
    if (scan.triangles.empty())
        throw std::invalid_argument("marker detection needs a triangulated scan, not a point cloud");
    std::vector<bool> body = bodyVertices(scan, mp);
    // Cheap prefilter against the brightest skin; the local test below decides.
    std::vector<double> grays;
    for (std::size_t v = 0; v < scan.vertexCount(); ++v)
        if (body[v]) grays.push_back(scan.gray[v]);
    std::sort(grays.begin(), grays.end());
    double bright = grays.empty() ? 0 : grays[grays.size() * 95 / 100];
    std::vector<bool> isCandidate(scan.vertexCount(), false);
    std::vector<std::uint32_t> candidates;
    for (std::uint32_t v = 0; v < scan.vertexCount(); ++v)
        if (body[v] && scan.gray[v] < mp.darkRatio * bright) isCandidate[v] = true, candidates.push_back(v);
    VertexGrid grid(scan, body, mp.toneOuter);
    std::vector<double> tones = localTones(scan, candidates, isCandidate, grid, mp);
    std::vector<std::uint32_t> dark;
    std::vector<double> darkTones;
    for (std::size_t i = 0; i < candidates.size(); ++i)
        if (tones[i] > 0 && scan.gray[candidates[i]] < mp.darkRatio * tones[i])
            dark.push_back(candidates[i]), darkTones.push_back(tones[i]);
    std::vector<Observation> obs = observations(scan, dark, darkTones);
    MarkerDetection result;
    double dotArea = M_PI * 0.25 * mp.markerDiameter * mp.markerDiameter;
    std::vector<Observation> kept;
    for (Observation& o : obs) {
        measureObservation(scan, o);
        if (o.area < mp.minAreaFraction * dotArea)
            ++result.rejectedSmall;
        else
            kept.push_back(std::move(o));
    }
    result.markers = mergeObservations(scan, kept, mp);
    return result;
}

} // namespace soma::landmarks
