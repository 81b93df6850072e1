#include "nodes/clean/orientation.h"
#include "geometry/mesh_topology.h"
#include "geometry/mesh_geometry.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <queue>
#include <utility>
#include <vector>

namespace soma::clean {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

constexpr double kMaxDive = 0.5; ///< sine of the steepest downward ray that may escape (30 degrees below horizontal)

/// Each triangle's piece (breadth-first over shared edges) after re-winding every triangle to
/// run each shared edge the other way from its neighbour. Returns the number of pieces.
std::size_t agreeWithinPieces(io::Mesh& mesh, std::vector<std::uint32_t>& piece, std::size_t& rewound) {
    const std::size_t n = mesh.triangles.size();
    // Edge -> the (at most two) triangles on it.
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> edges;
    edges.reserve(2 * n);
    for (std::uint32_t t = 0; t < n; ++t)
        for (int k = 0; k < 3; ++k) edges[geometry::triangleEdgeKey(mesh.triangles[t], k)].push_back(t);
    const auto runs = [&](std::uint32_t t, std::uint32_t a, std::uint32_t b) { // does t run a -> b?
        for (int k = 0; k < 3; ++k)
            if (mesh.triangles[t][k] == a && mesh.triangles[t][(k + 1) % 3] == b) return true;
        return false;
    };
    piece.assign(n, UINT32_MAX);
    std::size_t pieces = 0;
    for (std::uint32_t seed = 0; seed < n; ++seed) {
        if (piece[seed] != UINT32_MAX) continue;
        std::queue<std::uint32_t> open;
        open.push(seed), piece[seed] = std::uint32_t(pieces);
        while (!open.empty()) {
            const std::uint32_t t = open.front();
            open.pop();
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
                const auto& on = edges[geometry::edgeKey(a, b)];
                if (on.size() != 2) continue; // a border, or a non-manifold edge: no neighbour to agree with
                const std::uint32_t u = on[0] == t ? on[1] : on[0];
                if (piece[u] != UINT32_MAX) continue;
                if (runs(u, a, b)) std::swap(mesh.triangles[u][1], mesh.triangles[u][2]), ++rewound;
                piece[u] = std::uint32_t(pieces), open.push(u);
            }
        }
        ++pieces;
    }
    return pieces;
}

} // namespace

OrientationReport orientOutward(io::Mesh& mesh, std::size_t samples, double offset) {
    OrientationReport report;
    if (mesh.triangles.empty()) return report;
    std::vector<std::uint32_t> piece;
    report.pieces = agreeWithinPieces(mesh, piece, report.rewoundTriangles);

    Triangles triangles;
    triangles.reserve(mesh.triangles.size());
    const auto point = [&](std::uint32_t v) {
        return K::Point_3(mesh.positions[v][0], mesh.positions[v][1], mesh.positions[v][2]);
    };
    for (const io::Triangle& t : mesh.triangles) triangles.emplace_back(point(t[0]), point(t[1]), point(t[2]));
    Tree tree(triangles.begin(), triangles.end());
    tree.build();

    // Voting triangles: an even spread over each piece's triangles (in index order).
    std::vector<std::vector<std::uint32_t>> members(report.pieces);
    for (std::uint32_t t = 0; t < piece.size(); ++t) members[piece[t]].push_back(t);
    std::vector<std::uint32_t> voters, voterPiece;
    for (std::uint32_t p = 0; p < members.size(); ++p) {
        const std::size_t m = members[p].size(), take = std::min(m, samples);
        for (std::size_t i = 0; i < take; ++i) voters.push_back(members[p][i * m / take]), voterPiece.push_back(p);
    }
    std::vector<int> vote(voters.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, voters.size(), 64),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const io::Triangle& t = mesh.triangles[voters[i]];
            const io::Vec3f n = geometry::triangleNormal(mesh, t);
            if (n[0] == 0 && n[1] == 0 && n[2] == 0) continue;
            const K::Point_3 c = CGAL::centroid(point(t[0]), point(t[1]), point(t[2]));
            const K::Vector_3 dir(n[0], n[1], n[2]);
            // A ray escapes toward a scanner only if it does not dive under the body: nothing is
            // seen from below the floor, so a downward ray meeting nothing is no evidence.
            const bool outEscapes = dir.z() > -kMaxDive && !tree.do_intersect(K::Ray_3(c + offset * dir, dir));
            const bool inEscapes = -dir.z() > -kMaxDive && !tree.do_intersect(K::Ray_3(c - offset * dir, -dir));
            vote[i] = int(outEscapes) - int(inEscapes);
        }
    });
    std::vector<long> total(report.pieces, 0), votes(report.pieces, 0);
    for (std::size_t i = 0; i < voters.size(); ++i)
        total[voterPiece[i]] += vote[i], votes[voterPiece[i]] += vote[i] != 0;

    std::vector<char> flip(report.pieces, 0);
    for (std::size_t p = 0; p < report.pieces; ++p) {
        if (votes[p] == 0) ++report.undecidedPieces;
        if (total[p] < 0) flip[p] = 1, ++report.flippedPieces, report.flippedTriangles += members[p].size();
    }
    std::vector<char> flipVertex(mesh.positions.size(), 0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        if (flip[piece[t]]) {
            std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
            for (std::uint32_t v : mesh.triangles[t]) flipVertex[v] = 1;
        }
    if (mesh.normals.size() == mesh.positions.size())
        for (std::size_t v = 0; v < flipVertex.size(); ++v)
            if (flipVertex[v]) mesh.normals[v] = {-mesh.normals[v][0], -mesh.normals[v][1], -mesh.normals[v][2]};
    return report;
}

} // namespace soma::clean
