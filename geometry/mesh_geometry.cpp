#include "geometry/mesh_geometry.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace soma::geometry {

namespace {

std::array<double, 3> sub(const io::Vec3f& a, const io::Vec3f& b) {
    return {double(a[0]) - b[0], double(a[1]) - b[1], double(a[2]) - b[2]};
}

std::array<double, 3> cross(const std::array<double, 3>& u, const std::array<double, 3>& v) {
    return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

std::uint32_t findRoot(std::vector<std::uint32_t>& parent, std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
}

template <typename T>
void keepEntries(std::vector<T>& values, const std::vector<std::uint32_t>& newIndex, std::size_t kept) {
    if (values.empty()) return;
    if (values.size() != newIndex.size())
        throw std::invalid_argument("mesh attribute has " + std::to_string(values.size()) + " entries for " +
                                    std::to_string(newIndex.size()) + " vertices");
    std::vector<T> out(kept);
    for (std::size_t v = 0; v < newIndex.size(); ++v)
        if (newIndex[v] != UINT32_MAX) out[newIndex[v]] = values[v];
    values.swap(out);
}

} // namespace

io::Vec3f triangleNormal(const io::Mesh& mesh, const io::Triangle& t) {
    const auto& p = mesh.positions;
    std::array<double, 3> n = cross(sub(p[t[1]], p[t[0]]), sub(p[t[2]], p[t[0]]));
    double length = norm(n);
    if (!(length > 0)) return {0, 0, 0};
    return {float(n[0] / length), float(n[1] / length), float(n[2] / length)};
}

std::vector<io::Vec3f> vertexNormals(const io::Mesh& mesh) {
    std::vector<std::array<double, 3>> sum(mesh.vertexCount(), {0, 0, 0});
    for (const io::Triangle& t : mesh.triangles) {
        // The cross product's length is twice the area: area weighting for free.
        std::array<double, 3> n =
            cross(sub(mesh.positions[t[1]], mesh.positions[t[0]]), sub(mesh.positions[t[2]], mesh.positions[t[0]]));
        for (std::uint32_t v : t)
            for (int k = 0; k < 3; ++k) sum[v][k] += n[k];
    }
    std::vector<io::Vec3f> normals(mesh.vertexCount(), {0, 0, 0});
    for (std::size_t v = 0; v < sum.size(); ++v) {
        double length = norm(sum[v]);
        if (length > 0) normals[v] = {float(sum[v][0] / length), float(sum[v][1] / length), float(sum[v][2] / length)};
    }
    return normals;
}

std::vector<double> vertexAreas(const io::Mesh& mesh) {
    std::vector<double> area(mesh.vertexCount(), 0.0);
    for (const io::Triangle& t : mesh.triangles) {
        const double a = triangleArea(mesh, t) / 3;
        for (std::uint32_t v : t) area[v] += a;
    }
    return area;
}

double meanEdgeLength(const io::Mesh& mesh) {
    if (mesh.triangles.empty()) return 0;
    double total = 0;
    for (const io::Triangle& t : mesh.triangles)
        for (int i = 0; i < 3; ++i) total += norm(sub(mesh.positions[t[i]], mesh.positions[t[(i + 1) % 3]]));
    return total / (3.0 * mesh.triangles.size());
}

VertexAdjacency vertexAdjacency(const io::Mesh& mesh) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    edges.reserve(mesh.triangles.size() * 6);
    for (const io::Triangle& f : mesh.triangles)
        for (int e = 0; e < 3; ++e) edges.emplace_back(f[e], f[(e + 1) % 3]), edges.emplace_back(f[(e + 1) % 3], f[e]);
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    VertexAdjacency adj;
    adj.start.assign(mesh.positions.size() + 1, 0);
    for (const auto& [a, b] : edges) ++adj.start[a + 1];
    std::partial_sum(adj.start.begin(), adj.start.end(), adj.start.begin());
    adj.next.reserve(edges.size());
    adj.length.reserve(edges.size());
    for (const auto& [a, b] : edges) {
        adj.next.push_back(b);
        adj.length.push_back(float(norm(sub(mesh.positions[a], mesh.positions[b]))));
    }
    return adj;
}

std::vector<std::uint32_t> vertexComponents(const io::Mesh& mesh, std::uint32_t* count) {
    std::vector<std::uint32_t> parent(mesh.vertexCount());
    std::iota(parent.begin(), parent.end(), 0u);
    for (const io::Triangle& t : mesh.triangles) {
        parent[findRoot(parent, t[0])] = findRoot(parent, t[1]);
        parent[findRoot(parent, t[1])] = findRoot(parent, t[2]);
    }
    std::vector<std::uint32_t> id(mesh.vertexCount(), UINT32_MAX), component(mesh.vertexCount());
    std::uint32_t next = 0;
    for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        std::uint32_t root = findRoot(parent, v);
        if (id[root] == UINT32_MAX) id[root] = next++;
        component[v] = id[root];
    }
    if (count) *count = next;
    return component;
}

io::Mesh compactMesh(const io::Mesh& mesh, const std::vector<bool>& keepVertex, const std::vector<bool>& keepTriangle,
                     bool dropUnreferenced) {
    std::vector<bool> keep = keepVertex;
    std::vector<io::Triangle> triangles;
    triangles.reserve(mesh.triangleCount());
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const io::Triangle& tri = mesh.triangles[t];
        if (keepTriangle[t] && keep[tri[0]] && keep[tri[1]] && keep[tri[2]]) triangles.push_back(tri);
    }
    if (dropUnreferenced) {
        std::vector<bool> used(mesh.vertexCount(), false);
        for (const io::Triangle& t : triangles)
            for (std::uint32_t v : t) used[v] = true;
        for (std::size_t v = 0; v < keep.size(); ++v) keep[v] = keep[v] && used[v];
    }
    std::vector<std::uint32_t> newIndex(mesh.vertexCount(), UINT32_MAX);
    std::uint32_t kept = 0;
    for (std::size_t v = 0; v < keep.size(); ++v)
        if (keep[v]) newIndex[v] = kept++;
    io::Mesh out = mesh;
    out.triangles.clear();
    for (io::Triangle t : triangles) out.triangles.push_back({newIndex[t[0]], newIndex[t[1]], newIndex[t[2]]});
    keepEntries(out.positions, newIndex, kept);
    keepEntries(out.normals, newIndex, kept);
    keepEntries(out.gray, newIndex, kept);
    keepEntries(out.labels, newIndex, kept);
    for (auto& [name, values] : out.scalars) keepEntries(values, newIndex, kept);
    return out;
}

std::uint32_t duplicateVertex(io::Mesh& mesh, std::uint32_t v) {
    // Copies first: push_back may reallocate the array the reference points into.
    const io::Vec3f position = mesh.positions[v];
    mesh.positions.push_back(position);
    if (!mesh.normals.empty()) {
        const io::Vec3f n = mesh.normals[v];
        mesh.normals.push_back(n);
    }
    if (!mesh.gray.empty()) {
        const float g = mesh.gray[v];
        mesh.gray.push_back(g);
    }
    if (!mesh.labels.empty()) {
        const std::int32_t l = mesh.labels[v];
        mesh.labels.push_back(l);
    }
    for (auto& [name, values] : mesh.scalars) {
        const float x = values[v];
        values.push_back(x);
    }
    return static_cast<std::uint32_t>(mesh.positions.size() - 1);
}

} // namespace soma::geometry
