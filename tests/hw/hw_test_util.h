#pragma once
// Shared helpers for the hw suite: topology counts on meshes, and finding ../shared/data.
#include "io/mesh.h"

#include <filesystem>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

namespace soma::hw::test {

/// V - E + F: 2 for a closed genus-0 surface, 0 for a torus.
inline long eulerCharacteristic(const io::Mesh& m) {
    std::unordered_map<std::uint64_t, int> edges;
    for (const io::Triangle& t : m.triangles)
        for (int e = 0; e < 3; ++e) {
            std::uint64_t a = t[e], b = t[(e + 1) % 3];
            edges[(std::min(a, b) << 32) | std::max(a, b)]++;
        }
    return static_cast<long>(m.vertexCount()) - static_cast<long>(edges.size()) + static_cast<long>(m.triangleCount());
}

inline std::size_t componentCount(const io::Mesh& m) {
    std::vector<std::uint32_t> parent(m.vertexCount());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    for (const io::Triangle& t : m.triangles) parent[find(t[0])] = find(t[1]), parent[find(t[1])] = find(t[2]);
    std::set<std::uint32_t> roots;
    for (std::uint32_t v = 0; v < m.vertexCount(); ++v) roots.insert(find(v));
    return roots.size();
}

#ifdef SOMA_SHARED_DATA
/// The shared data folder (SOMA_SHARED_DATA) where it holds `folder` (e.g. "makehuman"), else "".
inline std::string sharedDataWith(const std::string& folder) {
    const std::string dir = SOMA_SHARED_DATA;
    return std::filesystem::is_directory(dir + "/" + folder) ? dir : std::string();
}
#endif

} // namespace soma::hw::test

/// Skips the test, saying which `tests` ("MakeHuman") are skipped, where `dataDir` is "" (no shared data).
#define SOMA_SKIP_WITHOUT_SHARED_DATA(dataDir, tests)                                                                  \
    if ((dataDir).empty()) GTEST_SKIP() << "shared data not found at " SOMA_SHARED_DATA " (" tests " tests skipped)"
