#pragma once
/// \file mesh_topology.h
/// \brief Edge incidence of a triangle list: the one place that knows how an undirected edge is
/// keyed and what its use count means (1: boundary, 2: manifold, more: non-manifold). Readers,
/// cleaning, remeshing, scan statistics and mesh statistics all count edges this way.
///
/// Templates over the triangle type so that io::Triangle and openvdb::Vec3I both work.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

namespace soma::geometry {

/// \brief The key of the undirected edge {a, b}: the same for (a, b) and (b, a).
/// \param a one end's vertex index
/// \param b the other end's vertex index
/// \return min(a, b) in the high 32 bits, max(a, b) in the low 32 bits
inline std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
    return static_cast<std::uint64_t>(std::min(a, b)) << 32 | std::max(a, b);
}

/// \brief The key of edge i (from corner i to corner i + 1) of triangle t.
/// \param t a triangle: t[0], t[1], t[2] are vertex indices (io::Triangle, openvdb::Vec3I)
/// \param i the edge, 0, 1 or 2 (edge 2 runs from corner 2 to corner 0)
template <class Tri>
std::uint64_t triangleEdgeKey(const Tri& t, int i) {
    return edgeKey(static_cast<std::uint32_t>(t[i]), static_cast<std::uint32_t>(t[(i + 1) % 3]));
}

/// How many triangles use each undirected edge.
using EdgeUses = std::unordered_map<std::uint64_t, int>;

/// \brief How many triangles use each undirected edge of `triangles`.
///
/// Triangles with a repeated corner index have no proper edges (they are degenerate, counted
/// elsewhere) and are left out: counting (a, a) or (a, b) twice would fake manifold edges.
/// \param triangles the triangle list (indices are not checked against any vertex count)
/// \return edgeKey -> use count, for every edge used at least once
template <class Tri>
EdgeUses countEdgeUses(const std::vector<Tri>& triangles) {
    EdgeUses uses;
    uses.reserve(triangles.size() * 2);
    for (const Tri& t : triangles) {
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
        for (int i = 0; i < 3; ++i) ++uses[triangleEdgeKey(t, i)];
    }
    return uses;
}

struct OpenEdges {
    std::size_t boundary = 0;    ///< edges used by one triangle
    std::size_t nonManifold = 0; ///< edges used by three or more
};

/// \brief Boundary (used once) and non-manifold (used three or more times) edges in `uses`.
/// \param uses edge use counts, as countEdgeUses gives them
inline OpenEdges countOpenEdges(const EdgeUses& uses) {
    OpenEdges e;
    for (const auto& [key, n] : uses) e.boundary += n == 1, e.nonManifold += n > 2;
    return e;
}

/// \brief Boundary loops: connected components of the graph of boundary edges (a hole is one
/// loop). Two holes that share a vertex count as one.
/// \param uses edge use counts, as countEdgeUses gives them
/// \return the number of loops; 0 for a closed mesh
inline std::size_t countBoundaryLoops(const EdgeUses& uses) {
    // Union-find over the boundary vertices only, renumbered densely.
    std::unordered_map<std::uint32_t, std::uint32_t> dense;
    std::vector<std::uint32_t> parent;
    auto node = [&](std::uint32_t v) {
        auto [it, added] = dense.try_emplace(v, static_cast<std::uint32_t>(parent.size()));
        if (added) parent.push_back(it->second);
        return it->second;
    };
    auto find = [&](std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (const auto& [key, n] : uses) {
        if (n != 1) continue;
        std::uint32_t a = find(node(static_cast<std::uint32_t>(key >> 32)));
        std::uint32_t b = find(node(static_cast<std::uint32_t>(key & 0xffffffffu)));
        parent[a] = b;
    }
    std::size_t loops = 0;
    for (std::uint32_t x = 0; x < parent.size(); ++x) loops += find(x) == x;
    return loops;
}

} // namespace soma::geometry
