#include "nodes/segment/sections.h"

#include "io/mesh_scalars.h"
#include "geometry/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace soma::segment {

double polygonArea(const std::vector<Vec2>& poly) {
    double twice = 0;
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
        const Vec2 &a = poly[i], &b = poly[(i + 1) % n];
        twice += a.x() * b.y() - b.x() * a.y();
    }
    return std::abs(twice) / 2;
}

Vec2 polygonCentroid(const std::vector<Vec2>& poly) {
    double twice = 0;
    Vec2 c(0, 0), mean(0, 0);
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
        const Vec2 &a = poly[i], &b = poly[(i + 1) % n];
        double cross = a.x() * b.y() - b.x() * a.y();
        twice += cross;
        c += (a + b) * cross;
        mean += a;
    }
    if (std::abs(twice) < 1e-14) return poly.empty() ? mean : Vec2(mean / double(poly.size()));
    return c / (3 * twice);
}

double closedPerimeter(const std::vector<Vec2>& poly) {
    double length = 0;
    for (std::size_t i = 0, n = poly.size(); i < n && n > 1; ++i) length += (poly[(i + 1) % n] - poly[i]).norm();
    return length;
}

double SectionLoop::area() const { return closed ? polygonArea(points) : 0.0; }
Vec2 SectionLoop::centroid() const { return polygonCentroid(points); }

double SectionLoop::perimeter() const {
    double length = closedPerimeter(points);
    if (!closed && points.size() > 1) length -= (points.back() - points.front()).norm();
    return length;
}

bool SectionLoop::contains(const Vec2& p) const {
    bool inside = false;
    for (std::size_t i = 0, n = points.size(), j = n - 1; i < n; j = i++) {
        const Vec2 &a = points[i], &b = points[j];
        if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
            inside = !inside;
    }
    return inside;
}

MeshSlicer::MeshSlicer(const io::Mesh& mesh, const Vec3& normal, const Vec3& u, const Vec3& v, double bucket)
    : mesh_(mesh), n_(normal.normalized()), u_(u.normalized()), v_(v.normalized()), bucket_(bucket) {
    heights_.resize(mesh.positions.size());
    min_ = 1e300, max_ = -1e300;
    for (std::size_t i = 0; i < heights_.size(); ++i) {
        heights_[i] = toVec3(mesh.positions[i]).dot(n_);
        min_ = std::min(min_, heights_[i]), max_ = std::max(max_, heights_[i]);
    }
    if (heights_.empty()) min_ = max_ = 0;
    buckets_.resize(std::size_t((max_ - min_) / bucket_) + 2);
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& f = mesh.triangles[t];
        double lo = std::min({heights_[f[0]], heights_[f[1]], heights_[f[2]]});
        double hi = std::max({heights_[f[0]], heights_[f[1]], heights_[f[2]]});
        for (auto b = std::size_t((lo - min_) / bucket_); b <= std::size_t((hi - min_) / bucket_); ++b)
            buckets_[b].push_back(t);
    }
}

std::vector<SectionLoop> MeshSlicer::section(double h) const {
    std::vector<SectionLoop> loops;
    if (h < min_ || h > max_) return loops;
    struct Crossing {
        Vec2 uv;
        std::int32_t label = 0;
        float measured = 0;
        std::uint64_t next[2] = {0, 0};
        int links = 0;
        bool used = false;
    };
    std::unordered_map<std::uint64_t, Crossing> crossings;
    const bool labelled = mesh_.labels.size() == mesh_.positions.size();
    const std::vector<float>* measured = io::vertexScalar(mesh_, io::kMeasuredScalar);
    auto crossingOf = [&](std::uint32_t a, std::uint32_t b) -> std::uint64_t {
        std::uint64_t key = geometry::edgeKey(a, b);
        auto [it, fresh] = crossings.try_emplace(key);
        if (fresh) {
            double ha = heights_[a], hb = heights_[b], t = (h - ha) / (hb - ha);
            Vec3 p = toVec3(mesh_.positions[a]) * (1 - t) + toVec3(mesh_.positions[b]) * t;
            it->second.uv = {p.dot(u_), p.dot(v_)};
            if (labelled) it->second.label = mesh_.labels[t < 0.5 ? a : b];
            if (measured) it->second.measured = float((*measured)[a] * (1 - t) + (*measured)[b] * t);
        }
        return key;
    };
    auto link = [&](std::uint64_t from, std::uint64_t to) {
        Crossing& c = crossings[from];
        if (c.links < 2) c.next[c.links++] = to;
    };
    // A vertex exactly on the plane counts as above it, so every triangle crosses 0 or 2 edges.
    for (std::uint32_t t : buckets_[std::size_t((h - min_) / bucket_)]) {
        const auto& f = mesh_.triangles[t];
        std::uint64_t found[2];
        int count = 0;
        for (int e = 0; e < 3 && count < 2; ++e) {
            std::uint32_t a = f[e], b = f[(e + 1) % 3];
            if ((heights_[a] < h) != (heights_[b] < h)) found[count++] = crossingOf(a, b);
        }
        if (count == 2) link(found[0], found[1]), link(found[1], found[0]);
    }
    auto walk = [&](std::uint64_t start, SectionLoop& loop) {
        std::uint64_t previous = 0, current = start;
        bool first = true;
        for (;;) {
            Crossing& c = crossings[current];
            if (c.used) return true; // back at the start: closed
            c.used = true;
            loop.points.push_back(c.uv);
            if (labelled) loop.labels.push_back(c.label);
            if (measured) loop.measured.push_back(c.measured);
            std::uint64_t next = 0;
            bool found = false;
            for (int k = 0; k < c.links; ++k)
                if (first || c.next[k] != previous) {
                    next = c.next[k], found = true;
                    break;
                }
            if (!found) return false;
            first = false;
            previous = current, current = next;
        }
    };
    // Open chains (holes) first from their ends, so each becomes one polyline; then closed loops.
    for (auto& [key, c] : crossings)
        if (!c.used && c.links == 1) {
            SectionLoop loop;
            walk(key, loop);
            loop.closed = false;
            if (loop.points.size() >= 2) loops.push_back(std::move(loop));
        }
    for (auto& [key, c] : crossings)
        if (!c.used) {
            SectionLoop loop;
            loop.closed = walk(key, loop);
            if (loop.points.size() >= 3) loops.push_back(std::move(loop));
        }
    return loops;
}

namespace {

/// Calls visit(along, i, t) for every edge (i, i + 1) of a closed loop that the line through p
/// along unit dir crosses: `along` is the crossing's offset from p along dir, t its place on the
/// edge from point i.
template <class Visit>
void forEachCrossing(const SectionLoop& loop, const Vec2& p, const Vec2& dir, Visit&& visit) {
    const Vec2 normal(-dir.y(), dir.x());
    for (std::size_t i = 0, n = loop.points.size(); i < n; ++i) {
        Vec2 a = loop.points[i] - p, b = loop.points[(i + 1) % n] - p;
        double sa = a.dot(normal), sb = b.dot(normal);
        if ((sa < 0) == (sb < 0)) continue;
        double t = sa / (sa - sb);
        visit((a + (b - a) * t).dot(dir), i, t);
    }
}

} // namespace

double chordLength(const std::vector<SectionLoop>& loops, const Vec2& p, const Vec2& dir, Vec2* interval) {
    double total = 0;
    if (interval) *interval = {0, 0};
    std::vector<double> ts;
    for (const SectionLoop& loop : loops) {
        if (!loop.closed) continue;
        ts.clear();
        forEachCrossing(loop, p, dir, [&](double along, std::size_t, double) { ts.push_back(along); });
        std::sort(ts.begin(), ts.end());
        for (std::size_t i = 0; i + 1 < ts.size(); i += 2) {
            total += ts[i + 1] - ts[i];
            if (interval && ts[i] <= 0 && ts[i + 1] >= 0) *interval = {ts[i], ts[i + 1]};
        }
    }
    return total;
}

std::optional<ChordEnds> outerChord(const std::vector<SectionLoop>& loops, const Vec2& p, const Vec2& dir) {
    std::optional<ChordEnds> ends;
    for (const SectionLoop& loop : loops) {
        if (!loop.closed) continue;
        forEachCrossing(loop, p, dir, [&](double along, std::size_t i, double t) {
            const std::size_t j = (i + 1) % loop.points.size();
            float measured = loop.measured.empty() ? 1.0f : float(loop.measured[i] * (1 - t) + loop.measured[j] * t);
            if (!ends) ends = ChordEnds{along, along, measured, measured};
            if (along < ends->first) ends->first = along, ends->measuredFirst = measured;
            if (along > ends->last) ends->last = along, ends->measuredLast = measured;
        });
    }
    return ends;
}

std::vector<double> thicknessAcross(const std::vector<SectionLoop>& loops, double u0, double du, int n) {
    std::vector<double> thickness(std::size_t(std::max(n, 0)), 0.0);
    std::vector<std::vector<double>> crossings(thickness.size());
    for (const SectionLoop& loop : loops) {
        if (!loop.closed) continue;
        for (auto& c : crossings) c.clear();
        for (std::size_t i = 0, m = loop.points.size(); i < m; ++i) {
            const Vec2 &a = loop.points[i], &b = loop.points[(i + 1) % m];
            double lo = std::min(a.x(), b.x()), hi = std::max(a.x(), b.x());
            long k0 = std::max(0L, long(std::ceil((lo - u0) / du)) - 1),
                 k1 = std::min(long(n) - 1, long(std::floor((hi - u0) / du)) + 1);
            for (long k = k0; k <= k1; ++k) {
                double x = u0 + k * du;
                if (x < lo || x >= hi) continue; // half-open, so a vertex on the line counts once
                double t = (x - a.x()) / (b.x() - a.x());
                crossings[std::size_t(k)].push_back(a.y() + (b.y() - a.y()) * t);
            }
        }
        for (std::size_t k = 0; k < crossings.size(); ++k) {
            auto& c = crossings[k];
            std::sort(c.begin(), c.end());
            for (std::size_t i = 0; i + 1 < c.size(); i += 2) thickness[k] += c[i + 1] - c[i];
        }
    }
    return thickness;
}

std::vector<Vec2> clipHalfPlane(const std::vector<Vec2>& poly, const Vec2& normal, double offset) {
    std::vector<Vec2> out;
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
        const Vec2 &a = poly[i], &b = poly[(i + 1) % n];
        double da = a.dot(normal) - offset, db = b.dot(normal) - offset;
        if (da <= 0) out.push_back(a);
        if ((da <= 0) != (db <= 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

std::optional<std::pair<Vec2, Vec2>> centroidsAcross(const std::vector<Vec2>& polygon, const Vec2& point,
                                                     const Vec2& across) {
    const double offset = point.dot(across);
    const std::vector<Vec2> ahead = clipHalfPlane(polygon, -across, -offset),
                            behind = clipHalfPlane(polygon, across, offset);
    if (ahead.size() < 3 || behind.size() < 3) return std::nullopt;
    return std::pair{polygonCentroid(ahead), polygonCentroid(behind)};
}

} // namespace soma::segment
