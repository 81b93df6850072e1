#pragma once
// Shared helpers for the APT tests: phantoms to samples, values at world points.

#include "hw/phantoms.h"
#include "geometry/vec3.h"
#include "io/mesh.h"
#include "vdb/area_projection.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <random>
#include <vector>

namespace soma::test {

inline std::vector<openvdb::Vec3s> pointsOf(const io::Mesh& mesh) {
    std::vector<openvdb::Vec3s> points;
    for (const io::Vec3f& p : mesh.positions) points.push_back(geometry::toVec3s(p));
    return points;
}

inline std::vector<openvdb::Vec3I> trianglesOf(const io::Mesh& mesh) {
    std::vector<openvdb::Vec3I> triangles;
    for (const io::Triangle& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    return triangles;
}

inline vdb::SurfaceSamples samplesOf(const io::Mesh& mesh, double spacing) {
    return vdb::sampleTriangleMesh(mesh, spacing);
}

inline io::Mesh scaled(io::Mesh mesh, double k) {
    for (io::Vec3f& p : mesh.positions)
        for (float& x : p) x = static_cast<float>(x * k);
    return mesh;
}

/// Reverses the winding of about half the triangles (a mesh whose orientation cannot be trusted).
inline io::Mesh flipHalf(io::Mesh mesh, unsigned seed) {
    std::mt19937 rng(seed);
    for (io::Triangle& t : mesh.triangles)
        if (rng() & 1u) std::swap(t[1], t[2]);
    return mesh;
}

inline vdb::AreaProjectionSettings settings(double voxel, vdb::ProjectionKernel kernel = vdb::ProjectionKernel::Sphere,
                                            vdb::ProjectionSide side = vdb::ProjectionSide::Inward, double c = 0.5) {
    vdb::AreaProjectionSettings s;
    s.voxelSize = voxel;
    s.kernel = kernel;
    s.side = side;
    s.kernelScale = c;
    return s;
}

template <typename GridT>
double valueAt(const GridT& grid, const openvdb::Vec3d& world) {
    return grid.getConstAccessor().getValue(grid.transform().worldToIndexCellCentered(world));
}

/// A voxel whose value is at least that of each of its 26 neighbours.
struct LocalMaximum {
    openvdb::Coord ijk;
    double value = 0.0;
};

/// Every local maximum of a grid's active voxels above `threshold`, strongest first.
template <typename GridT>
std::vector<LocalMaximum> localMaxima(const GridT& grid, double threshold) {
    std::vector<LocalMaximum> maxima;
    auto acc = grid.getConstAccessor();
    for (auto it = grid.cbeginValueOn(); it; ++it) {
        const double v = *it;
        if (!(v > threshold)) continue;
        bool isMax = true;
        for (int dx = -1; dx <= 1 && isMax; ++dx)
            for (int dy = -1; dy <= 1 && isMax; ++dy)
                for (int dz = -1; dz <= 1 && isMax; ++dz)
                    if ((dx || dy || dz) && acc.getValue(it.getCoord().offsetBy(dx, dy, dz)) > v) isMax = false;
        if (isMax) maxima.push_back({it.getCoord(), v});
    }
    std::sort(maxima.begin(), maxima.end(),
              [](const LocalMaximum& a, const LocalMaximum& b) { return a.value > b.value; });
    return maxima;
}

/// The strongest `count` local maxima after non-maximum suppression: a maximum is dropped when a
/// stronger one kept already lies within `radiusVoxels` (Euclidean, index space).
inline std::vector<LocalMaximum> strongestSeparated(const std::vector<LocalMaximum>& maxima, std::size_t count,
                                                    double radiusVoxels) {
    std::vector<LocalMaximum> kept;
    for (const LocalMaximum& m : maxima) {
        if (kept.size() == count) break;
        bool near = false;
        for (const LocalMaximum& k : kept)
            if ((m.ijk - k.ijk).asVec3d().length() <= radiusVoxels) near = true;
        if (!near) kept.push_back(m);
    }
    return kept;
}

/// The largest value of a grid and where it is (world).
template <typename GridT>
std::pair<double, openvdb::Vec3d> maximum(const GridT& grid) {
    double best = -1;
    openvdb::Coord at;
    for (auto it = grid.cbeginValueOn(); it; ++it)
        if (*it > best) best = *it, at = it.getCoord();
    return {best, grid.transform().indexToWorld(at)};
}

} // namespace soma::test
