#include "nodes/values/mesh_stats.h"
#include "geometry/half_edge_mesh.h"
#include "geometry/mesh_geometry.h"
#include "geometry/mesh_topology.h"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

namespace soma::nodes {

MeshStats computeMeshStats(const io::Mesh& mesh) {
    MeshStats s;
    s.vertices = mesh.vertexCount();
    s.triangles = mesh.triangleCount();
    if (!mesh.positions.empty()) {
        s.min = s.max = mesh.positions.front();
        for (const io::Vec3f& p : mesh.positions)
            for (int k = 0; k < 3; ++k) s.min[k] = std::min(s.min[k], p[k]), s.max[k] = std::max(s.max[k], p[k]);
    }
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
                     double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) /
                    6.0;
        for (std::uint32_t v : t) referenced[v] = true;
    }
    geometry::EdgeUses edgeUses = geometry::countEdgeUses(mesh.triangles);
    geometry::OpenEdges open = geometry::countOpenEdges(edgeUses);
    s.boundaryEdges = open.boundary;
    s.nonManifoldEdges = open.nonManifold;
    s.boundaryLoops = geometry::countBoundaryLoops(edgeUses);
    // Components of the referenced vertices only: an unreferenced vertex is no part of the surface.
    std::uint32_t count = 0;
    const std::vector<std::uint32_t> component = geometry::vertexComponents(mesh, &count);
    std::vector<bool> counted(count, false);
    std::size_t used = 0;
    for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        if (!referenced[v]) continue;
        ++used;
        if (!counted[component[v]]) counted[component[v]] = true, ++s.components;
    }
    s.eulerCharacteristic =
        static_cast<long>(used) - static_cast<long>(edgeUses.size()) + static_cast<long>(s.triangles);
    return s;
}

namespace {

/// The hole sizes (each boundary loop's perimeter and span, longest first, at most 12) and what
/// a half-edge mesh cannot hold, from the half-edge facility.
std::string describeBoundaries(const io::Mesh& mesh) {
    const geometry::HalfEdgeMesh halfEdges(mesh);
    const std::vector<geometry::BoundaryLoop> loops = halfEdges.boundaryLoops();
    std::string text;
    if (!loops.empty()) {
        constexpr std::size_t kListed = 12;
        std::vector<std::string> sizes;
        for (std::size_t i = 0; i < std::min(kListed, loops.size()); ++i)
            sizes.push_back(fmt::format("{:.3f}/{:.3f}", loops[i].perimeter, loops[i].span));
        text += fmt::format("  boundary loops, longest first (perimeter/span across, m): {}", fmt::join(sizes, ", "));
        if (loops.size() > kListed)
            text += fmt::format(" and {} more, each under {:.3f} m around", loops.size() - kListed,
                                loops[kListed].perimeter);
        text += "\n";
    }
    if (std::size_t n = halfEdges.nonManifoldVertices().size(); n > 0)
        text += fmt::format("  {} non-manifold vertices (surfaces touching at a point)\n", n);
    if (std::size_t n = halfEdges.refusedTriangles().size(); n > 0)
        text += fmt::format(
            "  {} triangles a half-edge mesh cannot hold (a third triangle on an edge, or a fan that cannot link): "
            "holes are measured on the rest\n",
            n);
    return text;
}

} // namespace

std::string describeMesh(const io::Mesh& mesh) {
    MeshStats s = computeMeshStats(mesh);
    std::string text =
        fmt::format("  {} vertices, {} triangles{}\n  bounds [{:.4f}, {:.4f}, {:.4f}] .. [{:.4f}, {:.4f}, {:.4f}] m "
                    "(size {:.4f} x {:.4f} x {:.4f} m)\n",
                    s.vertices, s.triangles, mesh.isPointCloud() ? " (point cloud)" : "", s.min[0], s.min[1], s.min[2],
                    s.max[0], s.max[1], s.max[2], s.max[0] - s.min[0], s.max[1] - s.min[1], s.max[2] - s.min[2]);
    std::vector<std::string> attributes;
    if (!mesh.normals.empty()) attributes.push_back("normals");
    if (!mesh.gray.empty()) attributes.push_back("gray");
    if (!mesh.labels.empty()) attributes.push_back("labels");
    for (const auto& [name, values] : mesh.scalars) attributes.push_back(name);
    if (!attributes.empty()) text += fmt::format("  attributes: {}\n", fmt::join(attributes, ", "));
    if (mesh.isPointCloud()) return text;
    text += fmt::format(
        "  area {:.6f} m^2, {} component{}, {} boundary loop{} ({} boundary edges), {} non-manifold edges\n", s.area,
        s.components, s.components == 1 ? "" : "s", s.boundaryLoops, s.boundaryLoops == 1 ? "" : "s", s.boundaryEdges,
        s.nonManifoldEdges);
    if (s.closed()) {
        text += fmt::format("  closed: volume {:.6f} m^3 ({:.3f} L), Euler characteristic {}", s.volume,
                            s.volume * 1000, s.eulerCharacteristic);
        // An odd characteristic: surfaces pinched at a vertex, no genus.
        if (s.components == 1 && s.eulerCharacteristic % 2 == 0)
            text += fmt::format(", genus {}", (2 - s.eulerCharacteristic) / 2);
        text += "\n";
    }
    return text + describeBoundaries(mesh);
}

} // namespace soma::nodes
