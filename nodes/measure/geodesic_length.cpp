// Geodesic surface lengths through landmarks. The distance map (thesis, Experiment 1: "distance
// maps computed on the surface: when the mesh presents borders, the map at each border point is
// updated as the minimum between the current value due to the node propagation, and the sum of
// values at other points of the same contour border and the Euclidean distance between points")
// is implemented here as Dijkstra on the mesh vertices plus `steinerPoints` points per edge, every
// pair of nodes of a triangle joined by their straight distance (so the front moves across faces,
// not only along edges: 0.1-0.25% long at 5 points per edge instead of ~6% on the edge graph). When a
// border vertex is settled, every other vertex of the same border contour is relaxed by the
// Euclidean distance: the front jumps straight across the hole; moving along the border is
// ordinary propagation over the border edges. Two limits the thesis leaves implicit, for scans
// that are overlapping scanner patches rather than one merged mesh: a jump is at most `maxJump`
// long (a patch's outline is a contour too, and a chord across it would cut through the body),
// and a border vertex also steps to border vertices of other contours within `seamGap` (the
// cracks and overlaps between patches), steps that count as surface, not as bridged holes.
// The heat and exact methods run in geodesic_cgal.cpp.
#include "nodes/measure/geodesic_length.h"

#include "nodes/measure/geodesic_cgal.h"
#include "io/mesh_scalars.h"

#include <openvdb/math/Proximity.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <queue>
#include <stdexcept>
#include <unordered_map>

namespace soma::measure {
namespace {

using detail::TriangleSoup;

Point sub(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Point lerp(const Point& a, const Point& b, double t) {
    return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}
double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double dist(const Point& a, const Point& b) { return std::sqrt(dot(sub(a, b), sub(a, b))); }

TriangleSoup soupOf(const io::Mesh& mesh) {
    TriangleSoup s;
    for (const io::Vec3f& p : mesh.positions) s.positions.push_back({p[0], p[1], p[2]});
    s.triangles = mesh.triangles;
    if (const std::vector<float>* measured = io::vertexScalar(mesh, io::kMeasuredScalar))
        s.measured.assign(measured->begin(), measured->end());
    else
        s.measured.assign(mesh.vertexCount(), 1.0);
    return s;
}

/// Closest point of triangle abc to p as barycentric weights of a, b, c (OpenVDB's Ericson
/// Voronoi-region test); nullopt for a zero-area triangle, which that test divides by and whose
/// points its neighbours hold.
std::optional<std::array<double, 3>> closestBarycentric(const Point& p, const Point& a, const Point& b,
                                                        const Point& c) {
    const openvdb::Vec3d va(a.data()), vb(b.data()), vc(c.data());
    if ((vb - va).cross(vc - va).lengthSqr() == 0) return std::nullopt;
    openvdb::Vec3d uvw;
    openvdb::math::closestPointOnTriangleToPoint(va, vb, vc, openvdb::Vec3d(p.data()), uvw);
    return std::array<double, 3>{uvw[0], uvw[1], uvw[2]};
}

/// A landmark made a vertex of the soup: `vertex`, and how far the landmark was from the surface.
struct Site {
    std::uint32_t vertex = 0;
    double snap = 0;
};

std::uint32_t addVertex(TriangleSoup& s, const Point& p, double measured) {
    s.positions.push_back(p), s.measured.push_back(measured);
    return static_cast<std::uint32_t>(s.positions.size() - 1);
}

/// Splits every triangle holding edge (a, b) at the new vertex v (a point on that edge).
void splitEdge(TriangleSoup& s, std::uint32_t a, std::uint32_t b, std::uint32_t v) {
    std::size_t n = s.triangles.size();
    for (std::size_t f = 0; f < n; ++f) {
        io::Triangle t = s.triangles[f];
        for (int e = 0; e < 3; ++e) {
            std::uint32_t i = t[e], j = t[(e + 1) % 3], k = t[(e + 2) % 3];
            if (!((i == a && j == b) || (i == b && j == a))) continue;
            s.triangles[f] = {i, v, k}; // orientation kept: i -> v -> j is the old i -> j
            s.triangles.push_back({v, j, k});
            break;
        }
    }
}

/// Makes the surface point nearest `p` a vertex: an existing vertex within 1% of the triangle,
/// a split edge near an edge (no sliver triangles), else the triangle split in three.
Site insertSite(TriangleSoup& s, const Point& p) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t face = 0;
    std::array<double, 3> w{};
    for (std::size_t f = 0; f < s.triangles.size(); ++f) {
        const io::Triangle& t = s.triangles[f];
        std::optional<std::array<double, 3>> b =
            closestBarycentric(p, s.positions[t[0]], s.positions[t[1]], s.positions[t[2]]);
        if (!b) continue;
        Point q{};
        for (int c = 0; c < 3; ++c)
            q[c] = (*b)[0] * s.positions[t[0]][c] + (*b)[1] * s.positions[t[1]][c] + (*b)[2] * s.positions[t[2]][c];
        if (double d = dist(p, q); d < best) best = d, face = f, w = *b;
    }
    if (!std::isfinite(best)) return {0, best}; // every triangle has zero area
    const io::Triangle t = s.triangles[face];
    constexpr double kNear = 0.01;
    int top = static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin());
    if (w[top] > 1 - kNear) return {t[top], dist(p, s.positions[t[top]])};
    int low = static_cast<int>(std::min_element(w.begin(), w.end()) - w.begin());
    if (w[low] < kNear) {
        std::uint32_t a = t[(low + 1) % 3], b = t[(low + 2) % 3];
        double u = w[(low + 2) % 3] / (w[(low + 1) % 3] + w[(low + 2) % 3]);
        std::uint32_t v =
            addVertex(s, lerp(s.positions[a], s.positions[b], u), (1 - u) * s.measured[a] + u * s.measured[b]);
        splitEdge(s, a, b, v);
        return {v, dist(p, s.positions[v])};
    }
    Point q{};
    double m = 0;
    for (int i = 0; i < 3; ++i) {
        for (int c = 0; c < 3; ++c) q[c] += w[i] * s.positions[t[i]][c];
        m += w[i] * s.measured[t[i]];
    }
    std::uint32_t v = addVertex(s, q, m);
    s.triangles[face] = {t[0], t[1], v};
    s.triangles.push_back({t[1], t[2], v});
    s.triangles.push_back({t[2], t[0], v});
    return {v, best};
}

/// The mesh as a graph: vertices, then `k` Steiner points per edge; each node joins every other
/// node of its triangles. Border contours list their vertices for the hole jumps.
class SurfaceGraph {
public:
    SurfaceGraph(const TriangleSoup& s, int k, double seamGap) : soup_(s), k_(std::max(0, k)), seamGap_(seamGap) {
        buildEdges();
        buildIncidence();
        buildContours();
        if (seamGap_ > 0) buildBorderGrid();
    }
    std::size_t nodeCount() const { return soup_.positions.size() + edges_.size() * k_; }

    Point position(std::size_t n) const {
        if (n < soup_.positions.size()) return soup_.positions[n];
        auto [e, i] = steiner(n);
        return lerp(soup_.positions[edges_[e][0]], soup_.positions[edges_[e][1]], double(i + 1) / (k_ + 1));
    }
    double value(std::size_t n, const std::vector<double>& perVertex) const {
        if (n < soup_.positions.size()) return perVertex[n];
        auto [e, i] = steiner(n);
        double t = double(i + 1) / (k_ + 1);
        return (1 - t) * perVertex[edges_[e][0]] + t * perVertex[edges_[e][1]];
    }
    /// Calls f(neighbour) for every node sharing a triangle with n (n itself excluded).
    template <class F>
    void forNeighbours(std::size_t n, F&& f) const {
        auto visitFace = [&](std::uint32_t face) {
            for (int c = 0; c < 3; ++c)
                if (soup_.triangles[face][c] != n) f(std::size_t{soup_.triangles[face][c]});
            for (int c = 0; c < 3; ++c)
                for (int i = 0; i < k_; ++i)
                    if (std::size_t m = steinerNode(faceEdges_[face][c], i); m != n) f(m);
        };
        if (n < soup_.positions.size()) {
            for (std::uint32_t i = vertexFaceStart_[n]; i < vertexFaceStart_[n + 1]; ++i) visitFace(vertexFaces_[i]);
        } else {
            std::size_t e = steiner(n).first;
            for (std::uint32_t i = edgeFaceStart_[e]; i < edgeFaceStart_[e + 1]; ++i) visitFace(edgeFaces_[i]);
        }
    }
    /// The other vertices of n's border contour (empty when n is not a border vertex).
    const std::vector<std::uint32_t>& contourOf(std::size_t n) const {
        static const std::vector<std::uint32_t> none;
        return n < contourId_.size() && contourId_[n] >= 0 ? contours_[contourId_[n]] : none;
    }

    /// Calls f(w) for each border vertex w of another contour within seamGap of border vertex n.
    template <class F>
    void forSeamNeighbours(std::size_t n, F&& f) const {
        if (seamGap_ <= 0 || n >= contourId_.size() || contourId_[n] < 0) return;
        const Point& p = soup_.positions[n];
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy)
                for (long long dz = -1; dz <= 1; ++dz) {
                    auto it = borderGrid_.find(cellKey(cell(p[0]) + dx, cell(p[1]) + dy, cell(p[2]) + dz));
                    if (it == borderGrid_.end()) continue;
                    for (std::uint32_t w : it->second)
                        if (contourId_[w] != contourId_[n] && dist(p, soup_.positions[w]) <= seamGap_)
                            f(std::size_t{w});
                }
    }

private:
    long long cell(double c) const { return static_cast<long long>(std::floor(c / seamGap_)); }
    static std::uint64_t cellKey(long long x, long long y, long long z) {
        auto u = [](long long c) { return static_cast<std::uint64_t>(c + (1LL << 20)) & 0x1FFFFFu; };
        return u(x) * (std::uint64_t{1} << 42) + u(y) * (std::uint64_t{1} << 21) + u(z);
    }
    void buildBorderGrid() {
        for (std::uint32_t v = 0; v < contourId_.size(); ++v)
            if (contourId_[v] >= 0) {
                const Point& p = soup_.positions[v];
                borderGrid_[cellKey(cell(p[0]), cell(p[1]), cell(p[2]))].push_back(v);
            }
    }
    std::pair<std::size_t, int> steiner(std::size_t n) const {
        std::size_t i = n - soup_.positions.size();
        return {i / k_, static_cast<int>(i % k_)};
    }
    std::size_t steinerNode(std::uint32_t edge, int i) const {
        return soup_.positions.size() + std::size_t{edge} * k_ + i;
    }

    void buildEdges() {
        std::vector<std::pair<std::uint64_t, std::uint32_t>> halfedges; // (edge key, face * 3 + corner)
        for (std::size_t f = 0; f < soup_.triangles.size(); ++f)
            for (int c = 0; c < 3; ++c) {
                std::uint64_t a = soup_.triangles[f][c], b = soup_.triangles[f][(c + 1) % 3];
                halfedges.push_back(
                    {std::min(a, b) * soup_.positions.size() + std::max(a, b), static_cast<std::uint32_t>(f * 3 + c)});
            }
        std::sort(halfedges.begin(), halfedges.end());
        faceEdges_.assign(soup_.triangles.size(), {});
        edgeFaceStart_.push_back(0);
        for (std::size_t i = 0; i < halfedges.size();) {
            std::size_t j = i;
            std::uint64_t key = halfedges[i].first;
            auto id = static_cast<std::uint32_t>(edges_.size());
            edges_.push_back({static_cast<std::uint32_t>(key / soup_.positions.size()),
                              static_cast<std::uint32_t>(key % soup_.positions.size())});
            for (; j < halfedges.size() && halfedges[j].first == key; ++j) {
                faceEdges_[halfedges[j].second / 3][halfedges[j].second % 3] = id;
                edgeFaces_.push_back(halfedges[j].second / 3);
            }
            edgeFaceStart_.push_back(static_cast<std::uint32_t>(edgeFaces_.size()));
            i = j;
        }
    }
    void buildIncidence() {
        std::vector<std::uint32_t> count(soup_.positions.size() + 1, 0);
        for (const io::Triangle& t : soup_.triangles)
            for (std::uint32_t v : t) ++count[v + 1];
        vertexFaceStart_.assign(count.size(), 0);
        std::partial_sum(count.begin(), count.end(), vertexFaceStart_.begin());
        vertexFaces_.resize(soup_.triangles.size() * 3);
        std::vector<std::uint32_t> fill(vertexFaceStart_.begin(), vertexFaceStart_.end() - 1);
        for (std::size_t f = 0; f < soup_.triangles.size(); ++f)
            for (std::uint32_t v : soup_.triangles[f]) vertexFaces_[fill[v]++] = static_cast<std::uint32_t>(f);
    }
    /// Border edges (one triangle) joined at shared vertices into contours (union-find).
    void buildContours() {
        std::vector<std::uint32_t> parent(soup_.positions.size());
        std::iota(parent.begin(), parent.end(), 0u);
        auto find = [&](std::uint32_t v) {
            while (parent[v] != v) v = parent[v] = parent[parent[v]];
            return v;
        };
        std::vector<bool> border(soup_.positions.size(), false);
        for (std::size_t e = 0; e < edges_.size(); ++e)
            if (edgeFaceStart_[e + 1] - edgeFaceStart_[e] == 1) {
                border[edges_[e][0]] = border[edges_[e][1]] = true;
                parent[find(edges_[e][0])] = find(edges_[e][1]);
            }
        contourId_.assign(soup_.positions.size(), -1);
        std::vector<int> idOfRoot(soup_.positions.size(), -1);
        for (std::uint32_t v = 0; v < soup_.positions.size(); ++v) {
            if (!border[v]) continue;
            int& id = idOfRoot[find(v)];
            if (id < 0) id = static_cast<int>(contours_.size()), contours_.emplace_back();
            contourId_[v] = id;
            contours_[id].push_back(v);
        }
    }

    const TriangleSoup& soup_;
    int k_;
    double seamGap_;
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> borderGrid_;
    std::vector<std::array<std::uint32_t, 2>> edges_;
    std::vector<std::array<std::uint32_t, 3>> faceEdges_;
    std::vector<std::uint32_t> edgeFaceStart_, edgeFaces_, vertexFaceStart_, vertexFaces_;
    std::vector<int> contourId_;
    std::vector<std::vector<std::uint32_t>> contours_;
};

/// One leg's polyline (source first) with per-point measured values and off-surface segments.
struct Leg {
    double length = 0;
    std::vector<Point> points;
    std::vector<double> measured;
    std::vector<bool> offSurface;
    bool found = false;
};

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

/// Dijkstra with hole jumps from `from` until `to` is settled.
Leg distanceMapLeg(const SurfaceGraph& g, const TriangleSoup& s, std::uint32_t from, std::uint32_t to,
                   const GeodesicOptions& o) {
    std::vector<double> d(g.nodeCount(), std::numeric_limits<double>::infinity());
    std::vector<std::size_t> previous(g.nodeCount(), kNone);
    std::vector<bool> jumped(g.nodeCount(), false), settled(g.nodeCount(), false);
    using Entry = std::pair<double, std::size_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> front;
    d[from] = 0, front.push({0, from});
    auto relax = [&](std::size_t u, std::size_t w, bool jump) {
        double step = dist(g.position(u), g.position(w));
        if (jump && step > o.maxJump) return;
        if (double c = d[u] + step; c < d[w]) d[w] = c, previous[w] = u, jumped[w] = jump, front.push({c, w});
    };
    while (!front.empty()) {
        // Not a structured binding: C++17 lambdas cannot capture one (clang refuses).
        const double du = front.top().first;
        const std::size_t u = front.top().second;
        front.pop();
        if (settled[u] || du > d[u]) continue;
        settled[u] = true;
        if (u == to) break;
        g.forNeighbours(u, [&](std::size_t w) { relax(u, w, false); });
        if (!o.jumpHoles) continue;
        for (std::uint32_t w : g.contourOf(u))
            if (w != u) relax(u, w, true);
        g.forSeamNeighbours(u, [&](std::size_t w) { relax(u, w, false); });
    }
    Leg leg;
    if (!settled[to]) return leg;
    leg.found = true, leg.length = d[to];
    for (std::size_t n = to; n != kNone; n = previous[n]) {
        leg.points.push_back(g.position(n)), leg.measured.push_back(g.value(n, s.measured));
        if (previous[n] != kNone) leg.offSurface.push_back(jumped[n]);
    }
    std::reverse(leg.points.begin(), leg.points.end());
    std::reverse(leg.measured.begin(), leg.measured.end());
    std::reverse(leg.offSurface.begin(), leg.offSurface.end());
    return leg;
}

/// The path down a distance field (the heat method's, from `from`): from `to`, step to the node
/// of the surrounding triangles that minimises field + step length, while the field decreases.
Leg descendField(const SurfaceGraph& g, const TriangleSoup& s, const std::vector<double>& field, std::uint32_t from,
                 std::uint32_t to) {
    Leg leg;
    leg.length = field[to];
    std::size_t n = to;
    for (std::size_t steps = 0; steps < g.nodeCount(); ++steps) {
        leg.points.push_back(g.position(n)), leg.measured.push_back(g.value(n, s.measured));
        if (n == from) break;
        double fn = g.value(n, field), best = std::numeric_limits<double>::infinity();
        std::size_t next = kNone;
        g.forNeighbours(n, [&](std::size_t w) {
            double fw = g.value(w, field);
            if (double c = fw + dist(g.position(n), g.position(w)); fw < fn && c < best) best = c, next = w;
        });
        if (next == kNone) break; // a local minimum of an inexact field: finish straight (below)
        n = next;
    }
    if (n != from) leg.points.push_back(s.positions[from]), leg.measured.push_back(s.measured[from]);
    leg.found = std::isfinite(leg.length);
    leg.offSurface.assign(leg.points.size() - 1, false);
    std::reverse(leg.points.begin(), leg.points.end());
    std::reverse(leg.measured.begin(), leg.measured.end());
    return leg;
}

/// Joins the legs (each from its site's vertex to the next), with straight off-surface steps out
/// to, and back from, the landmarks that lie in holes (farther than holeSnapDistance from the mesh).
SurfacePath joinLegs(const std::vector<Leg>& legs, const std::vector<Point>& via, const std::vector<Site>& sites,
                     const GeodesicOptions& o) {
    SurfacePath path;
    auto push = [&](const Point& p, double measured, bool offSurface) {
        if (!path.points.empty()) path.offSurface.push_back(offSurface);
        path.points.push_back(p), path.measured.push_back(measured);
    };
    auto inHole = [&](std::size_t i) { return sites[i].snap > o.holeSnapDistance; };
    for (std::size_t i = 0; i < legs.size(); ++i) {
        const Leg& leg = legs[i];
        if (i == 0) {
            if (inHole(0)) push(via[0], 0, false), path.length += sites[0].snap;
            push(leg.points[0], leg.measured[0], inHole(0));
        }
        for (std::size_t p = 1; p < leg.points.size(); ++p) push(leg.points[p], leg.measured[p], leg.offSurface[p - 1]);
        path.length += leg.length;
        if (!inHole(i + 1)) continue;
        push(via[i + 1], 0, true), path.length += sites[i + 1].snap;
        if (i + 1 < legs.size()) push(leg.points.back(), leg.measured.back(), true), path.length += sites[i + 1].snap;
    }
    return path;
}

} // namespace

GeodesicMethod geodesicMethodFromName(const std::string& name) {
    if (name == "distance_map") return GeodesicMethod::DistanceMap;
    if (name == "heat") return GeodesicMethod::Heat;
    if (name == "exact") return GeodesicMethod::Exact;
    throw std::invalid_argument("unknown geodesic method '" + name + "' (expected distance_map, heat or exact)");
}

std::string geodesicMethodName(GeodesicMethod m) {
    switch (m) {
    case GeodesicMethod::DistanceMap: return "distance_map";
    case GeodesicMethod::Heat: return "heat";
    case GeodesicMethod::Exact: return "exact";
    }
    return "distance_map";
}

double bridgedLengthOf(const std::vector<Point>& points, const std::vector<double>& measured,
                       const std::vector<bool>& offSurface) {
    double bridged = 0;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        double length = dist(points[i], points[i + 1]);
        if (i < offSurface.size() && offSurface[i]) {
            bridged += length;
            continue;
        }
        double lo = std::min(measured[i], measured[i + 1]), hi = std::max(measured[i], measured[i + 1]);
        if (hi < 0.5)
            bridged += length;
        else if (lo < 0.5)
            bridged += length * (0.5 - lo) / (hi - lo); // measured is linear along the segment
    }
    return bridged;
}

SurfacePath geodesicPath(const io::Mesh& mesh, const std::vector<Point>& via, const GeodesicOptions& o,
                         const std::vector<std::string>& names) {
    SurfacePath failed;
    auto name = [&](std::size_t i) {
        return i < names.size() ? "landmark '" + names[i] + "'" : "path point " + std::to_string(i + 1);
    };
    if (via.size() < 2) return failed.error = "a surface path needs at least two landmarks", failed;
    if (mesh.triangles.empty()) return failed.error = "the mesh has no triangles", failed;
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
        for (std::uint32_t v : mesh.triangles[f])
            if (v >= mesh.vertexCount())
                return failed.error = "triangle " + std::to_string(f) + " names vertex " + std::to_string(v) + " of " +
                                      std::to_string(mesh.vertexCount()),
                       failed;
    TriangleSoup soup = soupOf(mesh);
    std::vector<Site> sites;
    for (std::size_t i = 0; i < via.size(); ++i) {
        sites.push_back(insertSite(soup, via[i]));
        if (!std::isfinite(sites.back().snap))
            return failed.error = "the mesh has no triangle of non-zero area", failed;
        if (sites.back().snap > o.maxSnapDistance)
            return failed.error = name(i) + " is " + std::to_string(int(std::lround(sites.back().snap * 1e3))) +
                                  " mm from the surface (at most " +
                                  std::to_string(int(std::lround(o.maxSnapDistance * 1e3))) + " mm)",
                   failed;
    }
    std::vector<std::uint32_t> vertices;
    for (const Site& s : sites) vertices.push_back(s.vertex);
    SurfaceGraph graph(soup, o.steinerPoints, o.seamGap);
    const GeodesicMethod method = o.method;
    std::vector<Leg> legs;
    try {
        std::vector<std::vector<double>> fields;
        if (method == GeodesicMethod::Heat)
            fields = detail::heatDistances(soup, {vertices.begin(), vertices.end() - 1});
        std::vector<detail::ExactLeg> exact;
        if (method == GeodesicMethod::Exact) exact = detail::exactShortestPaths(soup, vertices);
        for (std::size_t i = 0; i + 1 < vertices.size(); ++i) {
            if (method == GeodesicMethod::DistanceMap)
                legs.push_back(distanceMapLeg(graph, soup, vertices[i], vertices[i + 1], o));
            else if (method == GeodesicMethod::Heat)
                legs.push_back(descendField(graph, soup, fields[i], vertices[i], vertices[i + 1]));
            else {
                Leg leg;
                leg.found = exact[i].length >= 0, leg.length = exact[i].length;
                leg.points = exact[i].points, leg.measured = exact[i].measured;
                leg.offSurface.assign(leg.points.empty() ? 0 : leg.points.size() - 1, false);
                legs.push_back(std::move(leg));
            }
            if (!legs.back().found || legs.back().points.empty())
                return failed.error = name(i + 1) + " cannot be reached on the surface from " + name(i), failed;
        }
    } catch (const std::exception& e) {
        return failed.error = geodesicMethodName(method) + " geodesic: " + e.what(), failed;
    }
    SurfacePath path = joinLegs(legs, via, sites, o);
    path.bridgedLength = bridgedLengthOf(path.points, path.measured, path.offSurface);
    return path;
}

} // namespace soma::measure
