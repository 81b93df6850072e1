#include "nodes/values/mesh_stats.h"
#include "geometry/mesh_topology.h"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

namespace soma::nodes {

namespace {

struct DisjointSets {
    std::vector<std::uint32_t> parent;
    explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    std::uint32_t find(std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

} // namespace

MeshStats computeMeshStats(const io::Mesh& mesh) {
    MeshStats s;
    s.vertices = mesh.vertexCount();
    s.triangles = mesh.triangleCount();
    if (!mesh.positions.empty()) {
        s.min = s.max = mesh.positions.front();
        for (const io::Vec3f& p : mesh.positions)
            for (int k = 0; k < 3; ++k) s.min[k] = std::min(s.min[k], p[k]), s.max[k] = std::max(s.max[k], p[k]);
    }
    DisjointSets vertexSets(mesh.vertexCount());
    std::vector<bool> referenced(mesh.vertexCount(), false);
    for (const io::Triangle& t : mesh.triangles) {
        const io::Vec3f &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
        double u[3], v[3], n[3];
        for (int k = 0; k < 3; ++k) u[k] = double(b[k]) - a[k], v[k] = double(c[k]) - a[k];
        n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
        s.area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        // Divergence theorem: sum of signed tetrahedra against the origin.
        s.volume += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
                     double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
                     double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) / 6.0;
        for (std::uint32_t v : t) referenced[v] = true;
        vertexSets.unite(t[0], t[1]);
        vertexSets.unite(t[1], t[2]);
    }
    geometry::EdgeUses edgeUses = geometry::countEdgeUses(mesh.triangles);
    geometry::OpenEdges open = geometry::countOpenEdges(edgeUses);
    s.boundaryEdges = open.boundary;
    s.nonManifoldEdges = open.nonManifold;
    s.boundaryLoops = geometry::countBoundaryLoops(edgeUses);
    std::size_t used = 0;
    for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v)
        if (referenced[v]) ++used, s.components += vertexSets.find(v) == v;
    if (mesh.isPointCloud()) s.components = 0;
    s.eulerCharacteristic = static_cast<long>(used) - static_cast<long>(edgeUses.size()) + static_cast<long>(s.triangles);
    return s;
}

std::string describeMesh(const io::Mesh& mesh) {
    MeshStats s = computeMeshStats(mesh);
    std::string text = fmt::format("  {} vertices, {} triangles{}\n  bounds [{:.4f}, {:.4f}, {:.4f}] .. [{:.4f}, {:.4f}, {:.4f}] m "
                                   "(size {:.4f} x {:.4f} x {:.4f} m)\n",
                                   s.vertices, s.triangles, mesh.isPointCloud() ? " (point cloud)" : "", s.min[0], s.min[1],
                                   s.min[2], s.max[0], s.max[1], s.max[2], s.max[0] - s.min[0], s.max[1] - s.min[1],
                                   s.max[2] - s.min[2]);
    std::vector<std::string> attributes;
    if (!mesh.normals.empty()) attributes.push_back("normals");
    if (!mesh.gray.empty()) attributes.push_back("gray");
    if (!mesh.labels.empty()) attributes.push_back("labels");
    for (const auto& [name, values] : mesh.scalars) attributes.push_back(name);
    if (!attributes.empty()) text += fmt::format("  attributes: {}\n", fmt::join(attributes, ", "));
    if (mesh.isPointCloud()) return text;
    text += fmt::format("  area {:.6f} m^2, {} component{}, {} boundary loop{} ({} boundary edges), {} non-manifold edges\n",
                        s.area, s.components, s.components == 1 ? "" : "s", s.boundaryLoops, s.boundaryLoops == 1 ? "" : "s",
                        s.boundaryEdges, s.nonManifoldEdges);
    if (s.closed()) {
        text += fmt::format("  closed: volume {:.6f} m^3 ({:.3f} L), Euler characteristic {}", s.volume, s.volume * 1000,
                            s.eulerCharacteristic);
        if (s.components == 1) text += fmt::format(", genus {}", (2 - s.eulerCharacteristic) / 2);
        text += "\n";
    }
    return text;
}

} // namespace soma::nodes
