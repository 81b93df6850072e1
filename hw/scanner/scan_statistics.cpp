// Scan statistics and distances to the source surface, for the docs and the tests.
#include "hw/scanner/scanner.h"
#include "geometry/mesh_topology.h"
#include "geometry/proximity.h"
#include "geometry/vec3.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace soma::hw {

namespace {

using Vec3 = openvdb::Vec3d;

Vec3 at(const io::Mesh& m, std::uint32_t i) { return geometry::toVec3d(m.positions[i]); }

std::size_t countDegenerateTriangles(const io::Mesh& m) {
    std::size_t n = 0;
    for (const io::Triangle& t : m.triangles) {
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
            ++n;
            continue;
        }
        Vec3 a = at(m, t[0]), b = at(m, t[1]), c = at(m, t[2]);
        double area = 0.5 * (b - a).cross(c - a).length();
        double longest = std::max({(b - a).length(), (c - b).length(), (a - c).length()});
        n += area < 1e-12 || 2 * area / longest < 0.02 * longest;
    }
    return n;
}

std::size_t countDuplicateVertices(const io::Mesh& m) {
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> seen; // hash of the exact coordinates
    std::size_t n = 0;
    for (std::uint32_t v = 0; v < m.vertexCount(); ++v) {
        const io::Vec3f& p = m.positions[v];
        std::uint64_t h = std::hash<float>()(p[0]) * 0x9E3779B97F4A7C15ull ^
                          std::hash<float>()(p[1]) * 0xBF58476D1CE4E5B9ull ^ std::hash<float>()(p[2]);
        std::vector<std::uint32_t>& same = seen[h];
        bool duplicate = false;
        for (std::uint32_t u : same) duplicate = duplicate || m.positions[u] == p;
        n += duplicate;
        if (!duplicate) same.push_back(v);
    }
    return n;
}

} // namespace

ScanStatistics scanStatistics(const io::Mesh& scan) {
    ScanStatistics s;
    s.points = scan.vertexCount();
    s.triangles = scan.triangleCount();
    geometry::EdgeUses uses =
        geometry::countEdgeUses(scan.triangles); // repeated-index triangles count as degenerate only
    geometry::OpenEdges open = geometry::countOpenEdges(uses);
    s.boundaryEdges = open.boundary;
    s.nonManifoldEdges = open.nonManifold;
    s.boundaryLoops = geometry::countBoundaryLoops(uses);
    s.degenerateTriangles = countDegenerateTriangles(scan);
    s.duplicateVertices = countDuplicateVertices(scan);
    return s;
}

MeshDistance::MeshDistance(const io::Mesh& mesh, double reach) : mesh_(mesh), cell_(reach) {
    openvdb::Coord hi(std::numeric_limits<int>::min());
    lo_ = openvdb::Coord(std::numeric_limits<int>::max());
    for (const io::Vec3f& p : mesh.positions) {
        openvdb::Coord c = openvdb::Coord::floor(geometry::toVec3d(p) / cell_);
        lo_.minComponent(c), hi.maxComponent(c);
    }
    lo_ -= openvdb::Coord(1), hi += openvdb::Coord(1);
    dims_ = hi - lo_ + openvdb::Coord(1);
    buckets_.resize(std::size_t(dims_.x()) * dims_.y() * dims_.z());
    // A triangle goes to every cell its bounding box touches (triangles are small beside a cell).
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
        openvdb::Coord a(std::numeric_limits<int>::max()), b(std::numeric_limits<int>::min());
        for (std::uint32_t v : mesh.triangles[t]) {
            openvdb::Coord c = openvdb::Coord::floor(at(mesh, v) / cell_) - lo_;
            a.minComponent(c), b.maxComponent(c);
        }
        for (int x = a.x(); x <= b.x(); ++x)
            for (int y = a.y(); y <= b.y(); ++y)
                for (int z = a.z(); z <= b.z(); ++z)
                    buckets_[(std::size_t(x) * dims_.y() + y) * dims_.z() + z].push_back(t);
    }
}

double MeshDistance::nearest(const openvdb::Vec3d& p, openvdb::Vec3d& closest, std::int64_t& triangle) const {
    openvdb::Coord c = openvdb::Coord::floor(p / cell_) - lo_;
    double best = cell_;
    triangle = -1;
    for (int x = c.x() - 1; x <= c.x() + 1; ++x)
        for (int y = c.y() - 1; y <= c.y() + 1; ++y)
            for (int z = c.z() - 1; z <= c.z() + 1; ++z) {
                if (x < 0 || y < 0 || z < 0 || x >= dims_.x() || y >= dims_.y() || z >= dims_.z()) continue;
                for (std::uint32_t t : buckets_[(std::size_t(x) * dims_.y() + y) * dims_.z() + z]) {
                    const io::Triangle& tri = mesh_.triangles[t];
                    Vec3 q =
                        geometry::closestPointOnTriangle(p, at(mesh_, tri[0]), at(mesh_, tri[1]), at(mesh_, tri[2]));
                    double d = (q - p).length();
                    if (d < best) best = d, closest = q, triangle = t;
                }
            }
    return best;
}

double MeshDistance::operator()(const openvdb::Vec3d& p) const {
    Vec3 q;
    std::int64_t t;
    return nearest(p, q, t);
}

double MeshDistance::signedDistance(const openvdb::Vec3d& p) const {
    Vec3 q;
    std::int64_t t;
    double d = nearest(p, q, t);
    if (t < 0) return d;
    const io::Triangle& tri = mesh_.triangles[t];
    Vec3 n = (at(mesh_, tri[1]) - at(mesh_, tri[0])).cross(at(mesh_, tri[2]) - at(mesh_, tri[0]));
    return n.dot(p - q) < 0 ? -d : d;
}

std::vector<bool> coveredVertices(const io::Mesh& truth, const io::Mesh& scan, double radius) {
    // Hash the scan points by cell; a truth vertex is covered when a point lies within radius.
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
    auto key = [&](const openvdb::Coord& c) {
        return (std::uint64_t(c.x() + (1 << 20)) << 42) | (std::uint64_t(c.y() + (1 << 20)) << 21) |
               std::uint64_t(c.z() + (1 << 20));
    };
    for (std::uint32_t i = 0; i < scan.positions.size(); ++i)
        cells[key(openvdb::Coord::floor(at(scan, i) / radius))].push_back(i);
    std::vector<bool> covered(truth.vertexCount(), false);
    for (std::uint32_t v = 0; v < truth.vertexCount(); ++v) {
        Vec3 p = at(truth, v);
        openvdb::Coord c = openvdb::Coord::floor(p / radius);
        for (int dx = -1; dx <= 1 && !covered[v]; ++dx)
            for (int dy = -1; dy <= 1 && !covered[v]; ++dy)
                for (int dz = -1; dz <= 1 && !covered[v]; ++dz) {
                    auto it = cells.find(key(c + openvdb::Coord(dx, dy, dz)));
                    if (it == cells.end()) continue;
                    for (std::uint32_t i : it->second)
                        if ((at(scan, i) - p).lengthSqr() < radius * radius) {
                            covered[v] = true;
                            break;
                        }
                }
    }
    return covered;
}

} // namespace soma::hw
