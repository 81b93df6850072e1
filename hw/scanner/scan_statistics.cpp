// Scan statistics and distances to the source surface, for the docs and the tests.
#include "hw/scanner/scanner.h"
#include "io/mesh_topology.h"
#include "vdb/proximity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace soma::hw {

namespace {

using Vec3 = openvdb::Vec3d;

Vec3 at(const io::Mesh& m, std::uint32_t i) { return Vec3(m.positions[i][0], m.positions[i][1], m.positions[i][2]); }

} // namespace

ScanStatistics scanStatistics(const io::Mesh& scan) {
    ScanStatistics s;
    s.points = scan.vertexCount();
    s.triangles = scan.triangleCount();
    io::EdgeUses uses = io::countEdgeUses(scan.triangles);
    io::OpenEdges open = io::countOpenEdges(uses);
    s.boundaryEdges = open.boundary;
    s.nonManifoldEdges = open.nonManifold;
    s.boundaryLoops = io::countBoundaryLoops(uses);
    return s;
}

MeshDistance::MeshDistance(const io::Mesh& mesh, double reach) : mesh_(mesh), cell_(reach) {
    openvdb::Coord hi(std::numeric_limits<int>::min());
    lo_ = openvdb::Coord(std::numeric_limits<int>::max());
    for (const io::Vec3f& p : mesh.positions) {
        openvdb::Coord c = openvdb::Coord::floor(Vec3(p[0], p[1], p[2]) / cell_);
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
                for (int z = a.z(); z <= b.z(); ++z) buckets_[(std::size_t(x) * dims_.y() + y) * dims_.z() + z].push_back(t);
    }
}

double MeshDistance::operator()(const openvdb::Vec3d& p) const {
    openvdb::Coord c = openvdb::Coord::floor(p / cell_) - lo_;
    double best = cell_;
    for (int x = c.x() - 1; x <= c.x() + 1; ++x)
        for (int y = c.y() - 1; y <= c.y() + 1; ++y)
            for (int z = c.z() - 1; z <= c.z() + 1; ++z) {
                if (x < 0 || y < 0 || z < 0 || x >= dims_.x() || y >= dims_.y() || z >= dims_.z()) continue;
                for (std::uint32_t t : buckets_[(std::size_t(x) * dims_.y() + y) * dims_.z() + z]) {
                    const io::Triangle& tri = mesh_.triangles[t];
                    double d2 = vdb::pointTriangleDistanceSquared(p, at(mesh_, tri[0]), at(mesh_, tri[1]), at(mesh_, tri[2]));
                    best = std::min(best, std::sqrt(d2));
                }
            }
    return best;
}

std::vector<bool> coveredVertices(const io::Mesh& truth, const io::Mesh& scan, double radius) {
    // Hash the scan points by cell; a truth vertex is covered when a point lies within radius.
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
    auto key = [&](const openvdb::Coord& c) {
        return (std::uint64_t(c.x() + (1 << 20)) << 42) | (std::uint64_t(c.y() + (1 << 20)) << 21) | std::uint64_t(c.z() + (1 << 20));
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

std::vector<double> vertexAreas(const io::Mesh& mesh) {
    std::vector<double> area(mesh.vertexCount(), 0.0);
    for (const io::Triangle& t : mesh.triangles) {
        double a = 0.5 * (at(mesh, t[1]) - at(mesh, t[0])).cross(at(mesh, t[2]) - at(mesh, t[0])).length() / 3;
        for (std::uint32_t v : t) area[v] += a;
    }
    return area;
}

} // namespace soma::hw
