#include "nodes/remesh/level_set_remesh.h"

#include "geometry/mesh_topology.h"
#include "geometry/mesh_geometry.h"
#include "geometry/point_index.h"
#include "geometry/surface_distance.h"
#include "geometry/vec3.h"
#include "nodes/remesh/cgal_tools.h" // RemeshError, SelfIntersectionTest
#include "nodes/remesh/fidelity.h"   // summarizeDistances
#include "vdb/mesh_volume.h"

#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tree/LeafManager.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <tbb/parallel_for.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>
#include <set>
#include <unordered_set>

namespace soma::remesh {

namespace {

using openvdb::Coord;

/// Removes unreferenced vertices (volumeToMesh leaves some after adaptivity).
io::Mesh dropUnused(const io::Mesh& mesh) {
    return geometry::compactMesh(mesh, std::vector<bool>(mesh.vertexCount(), true),
                                 std::vector<bool>(mesh.triangleCount(), true), true);
}

double signedVolume(const io::Mesh& m, const std::vector<std::uint32_t>& triangles) {
    double v = 0;
    for (std::uint32_t t : triangles) {
        const io::Vec3f &a = m.positions[m.triangles[t][0]], &b = m.positions[m.triangles[t][1]],
                        &c = m.positions[m.triangles[t][2]];
        v += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
              double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
              double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) /
             6.0;
    }
    return v;
}

struct Lattice {
    Coord lo, hi; ///< inclusive, in units of the step
};

Lattice latticeOver(const io::Vec3f& lo, const io::Vec3f& hi, double step, int pad) {
    Lattice l;
    for (int k = 0; k < 3; ++k) {
        l.lo[k] = int(std::floor(lo[k] / step)) - pad;
        l.hi[k] = int(std::ceil(hi[k] / step)) + pad;
    }
    return l;
}

std::size_t latticeSize(const Lattice& l) {
    std::size_t n = 1;
    for (int k = 0; k < 3; ++k) n *= std::size_t(l.hi[k] - l.lo[k] + 1);
    return n;
}

/// `uses`: geometry::countEdgeUses(mesh.triangles).
io::Mesh closedPiecesOnly(const io::Mesh& mesh, const geometry::EdgeUses& uses) {
    std::uint32_t count = 0;
    std::vector<std::uint32_t> component = geometry::vertexComponents(mesh, &count);
    std::vector<bool> open(count, false);
    for (const io::Triangle& t : mesh.triangles)
        for (int i = 0; i < 3; ++i)
            if (uses.at(geometry::triangleEdgeKey(t, i)) != 2) open[component[t[i]]] = true;
    std::vector<bool> keep(mesh.vertexCount());
    for (std::size_t v = 0; v < keep.size(); ++v) keep[v] = !open[component[v]];
    return geometry::compactMesh(mesh, keep, std::vector<bool>(mesh.triangleCount(), true), true);
}

/// Moves every vertex onto the zero of f by `steps` Newton steps along the gradient (central
/// differences at an eighth of a voxel), all vertices per batch so f is evaluated in parallel.
/// The total move from `start` (the contoured positions) is clamped to half a voxel:
/// volumeToMesh's vertex lies within its cell's crossing edge, so the zero it stands for is no
/// farther away.
void newtonTowardZero(const ImplicitFunction& f, const std::vector<io::Vec3f>& start, io::Mesh& mesh, double voxel,
                      int steps) {
    const float h = float(voxel / 8), limit = float(voxel / 2);
    std::vector<io::Vec3f> probes(mesh.vertexCount() * 7);
    std::vector<float> values;
    for (int step = 0; step < steps; ++step) {
        for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
            probes[7 * v] = mesh.positions[v];
            for (int axis = 0; axis < 3; ++axis)
                for (int side = 0; side < 2; ++side) {
                    io::Vec3f q = mesh.positions[v];
                    q[axis] += side ? h : -h;
                    probes[7 * v + 1 + 2 * axis + side] = q;
                }
        }
        f(probes, values);
        for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
            const float* x = &values[7 * v];
            float g[3] = {(x[2] - x[1]) / (2 * h), (x[4] - x[3]) / (2 * h), (x[6] - x[5]) / (2 * h)};
            float g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
            if (!(g2 > 0) || !std::isfinite(x[0])) continue;
            io::Vec3f p = mesh.positions[v];
            for (int axis = 0; axis < 3; ++axis) p[axis] -= x[0] * g[axis] / g2;
            float d[3] = {p[0] - start[v][0], p[1] - start[v][1], p[2] - start[v][2]};
            float moved = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (moved > limit)
                for (int axis = 0; axis < 3; ++axis) p[axis] = start[v][axis] + d[axis] * limit / moved;
            mesh.positions[v] = p;
        }
    }
}

/// The triangles whose bounding boxes share a cell (of `cell` m) with the box of a triangle that
/// has a `moved` vertex: every triangle that a moved one can intersect, and the moved ones.
std::vector<std::uint32_t> trianglesNear(const io::Mesh& mesh, const std::vector<bool>& moved, double cell) {
    auto cellsOf = [&](const io::Triangle& t, auto&& visit) {
        std::int64_t lo[3], hi[3];
        for (int k = 0; k < 3; ++k) {
            float a = std::min({mesh.positions[t[0]][k], mesh.positions[t[1]][k], mesh.positions[t[2]][k]});
            float b = std::max({mesh.positions[t[0]][k], mesh.positions[t[1]][k], mesh.positions[t[2]][k]});
            lo[k] = std::int64_t(std::floor(a / cell)), hi[k] = std::int64_t(std::floor(b / cell));
        }
        for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
            for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
                for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
                    if (visit(std::uint64_t(x & 0x1fffff) << 42 | std::uint64_t(y & 0x1fffff) << 21 |
                              std::uint64_t(z & 0x1fffff)))
                        return true;
        return false;
    };
    std::unordered_set<std::uint64_t> marked;
    for (const io::Triangle& t : mesh.triangles)
        if (moved[t[0]] || moved[t[1]] || moved[t[2]])
            cellsOf(t, [&](std::uint64_t key) { return marked.insert(key), false; });
    std::vector<std::uint32_t> out;
    for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t)
        if (cellsOf(mesh.triangles[t], [&](std::uint64_t key) { return marked.count(key) > 0; })) out.push_back(t);
    return out;
}

/// The zero of f's samples on the fine lattice, by volumeToMesh: inactive voxels take the sign of
/// their side, so the band's edges are not read as surface.
io::Mesh contourSamples(const std::vector<Coord>& index, const std::vector<float>& values, const ContourOptions& o) {
    float background = 0;
    for (float v : values) background = std::max(background, std::abs(v));
    auto grid = openvdb::FloatGrid::create(std::max(background, 1e-6f));
    grid->setTransform(openvdb::math::Transform::createLinearTransform(o.voxel));
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    auto acc = grid->getAccessor();
    for (std::size_t i = 0; i < index.size(); ++i) acc.setValue(index[i], values[i]);
    openvdb::tools::signedFloodFill(grid->tree());
    return vdb::fromSoup(vdb::signedDistanceToMesh(*grid, 0.0, o.adaptivity));
}

} // namespace

std::vector<bool> piecesAtLeast(const io::Mesh& mesh, const std::vector<std::uint32_t>& component, std::uint32_t count,
                                double size, int axes) {
    std::vector<io::Vec3f> lo(count, {1e30f, 1e30f, 1e30f}), hi(count, {-1e30f, -1e30f, -1e30f});
    for (std::size_t v = 0; v < component.size(); ++v)
        for (int k = 0; k < 3; ++k) {
            lo[component[v]][k] = std::min(lo[component[v]][k], mesh.positions[v][k]);
            hi[component[v]][k] = std::max(hi[component[v]][k], mesh.positions[v][k]);
        }
    std::vector<bool> large(count, false);
    for (std::uint32_t c = 0; c < count; ++c) {
        int reached = 0;
        for (int k = 0; k < 3; ++k) reached += hi[c][k] - lo[c][k] >= size;
        large[c] = reached >= axes;
    }
    return large;
}

io::Mesh contourImplicit(const ImplicitFunction& f, const io::Vec3f& lo, const io::Vec3f& hi, const ContourOptions& o) {
    const int factor = std::max(1, o.coarseFactor);
    const double coarse = o.voxel * factor;
    Lattice c = latticeOver(lo, hi, coarse, 2);
    const std::size_t coarseCount = latticeSize(c);
    if (coarseCount > o.maxSamples)
        throw RemeshError(
            fmt::format("the bounding box ({:.3g} x {:.3g} x {:.3g} m) needs {} coarse samples at {} m, over the "
                        "bound of {}: wrong units, or a larger voxel",
                        hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], coarseCount, coarse, o.maxSamples));
    const int nx = c.hi[0] - c.lo[0] + 1, ny = c.hi[1] - c.lo[1] + 1, nz = c.hi[2] - c.lo[2] + 1;
    auto at = [&](int i, int j, int k) { return (std::size_t(k) * ny + j) * nx + i; };
    std::vector<io::Vec3f> points(coarseCount);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                points[at(i, j, k)] = {float((c.lo[0] + i) * coarse), float((c.lo[1] + j) * coarse),
                                       float((c.lo[2] + k) * coarse)};
    std::vector<float> values;
    f(points, values);
    // Cells whose corners change sign, and their neighbours, so thin crossings are not missed.
    std::vector<char> crossing(coarseCount, 0);
    for (int k = 0; k + 1 < nz; ++k)
        for (int j = 0; j + 1 < ny; ++j)
            for (int i = 0; i + 1 < nx; ++i) {
                bool neg = false, pos = false;
                for (int d = 0; d < 8; ++d)
                    (values[at(i + (d & 1), j + (d >> 1 & 1), k + (d >> 2))] < 0 ? neg : pos) = true;
                if (neg && pos) crossing[at(i, j, k)] = 1;
            }
    std::vector<Coord> cells;
    for (int k = 0; k + 1 < nz; ++k)
        for (int j = 0; j + 1 < ny; ++j)
            for (int i = 0; i + 1 < nx; ++i) {
                bool near = false;
                for (int dk = -1; dk <= 1 && !near; ++dk)
                    for (int dj = -1; dj <= 1 && !near; ++dj)
                        for (int di = -1; di <= 1 && !near; ++di) {
                            int a = i + di, b = j + dj, e = k + dk;
                            near = a >= 0 && b >= 0 && e >= 0 && a < nx && b < ny && e < nz && crossing[at(a, b, e)];
                        }
                if (near) cells.emplace_back(c.lo[0] + i, c.lo[1] + j, c.lo[2] + k);
            }
    if (cells.empty()) throw RemeshError("the implicit function has no zero crossing inside the scan's bounding box");
    // The coarse lattice misses zero sets thinner than a coarse cell (a gap of a few millimetres
    // between touching thighs reads as inside at every coarse corner around it), so the surface
    // can run out of the band, and a piece with such a hole is open: all of a MakeHuman body's
    // surface was dropped for 36 edges of one (remesh.poisson 8). The band grows by the coarse
    // cells around every open edge until the surface closes, a bounded number of times.
    constexpr int kGrowthRounds = 16;
    std::set<Coord> band(cells.begin(), cells.end());
    std::vector<Coord> fineIndex;
    std::vector<float> fineValues;
    for (int round = 0;; ++round) {
        const std::size_t fineCount = fineIndex.size() + cells.size() * std::size_t(factor) * factor * factor;
        if (fineCount > o.maxSamples)
            throw RemeshError(fmt::format(
                "the surface band needs {} samples at {} m, over the bound of {}: wrong units, or a larger voxel",
                fineCount, o.voxel, o.maxSamples));
        std::vector<io::Vec3f> added;
        for (const Coord& cell : cells)
            for (int dk = 0; dk < factor; ++dk)
                for (int dj = 0; dj < factor; ++dj)
                    for (int di = 0; di < factor; ++di) {
                        Coord ijk(cell[0] * factor + di, cell[1] * factor + dj, cell[2] * factor + dk);
                        fineIndex.push_back(ijk);
                        added.push_back({float(ijk[0] * o.voxel), float(ijk[1] * o.voxel), float(ijk[2] * o.voxel)});
                    }
        std::vector<float> addedValues;
        f(added, addedValues);
        fineValues.insert(fineValues.end(), addedValues.begin(), addedValues.end());
        io::Mesh mesh = dropUnused(contourSamples(fineIndex, fineValues, o));
        const geometry::EdgeUses uses = geometry::countEdgeUses(mesh.triangles);
        cells.clear();
        if (round < kGrowthRounds) {
            for (const io::Triangle& t : mesh.triangles)
                for (int i = 0; i < 3; ++i) {
                    if (uses.at(geometry::triangleEdgeKey(t, i)) == 2) continue;
                    const io::Vec3f& p = mesh.positions[t[i]];
                    Coord home(int(std::floor(p[0] / coarse)), int(std::floor(p[1] / coarse)),
                               int(std::floor(p[2] / coarse)));
                    for (int dk = -1; dk <= 1; ++dk)
                        for (int dj = -1; dj <= 1; ++dj)
                            for (int di = -1; di <= 1; ++di)
                                if (Coord next = home.offsetBy(di, dj, dk); band.insert(next).second)
                                    cells.push_back(next);
                }
        }
        // Open sheets can remain where the flood-filled sign disagrees with f far from the
        // surface (and on the last round); the closed pieces are the surface.
        if (cells.empty()) return closedPiecesOnly(mesh, uses);
    }
}

bool moveOntoZero(const ImplicitFunction& f, io::Mesh& mesh, double voxel, int steps) {
    if (steps <= 0) return false;
    const std::vector<io::Vec3f> contoured = mesh.positions;
    newtonTowardZero(f, contoured, mesh, voxel, steps);
    // Where two sheets of the surface lie within a voxel (fingers nearly touching) the moves can
    // make them cross: the crossing triangles and two rings around them go back to where they were
    // (one ring left 12 of 128 crossing vertices on the peers' MakeHuman input, two left none).
    // Every pair was tested once; after that, only triangles near those that went back.
    SelfIntersectionTest test(mesh);
    const std::vector<std::uint32_t>* suspects = nullptr;
    std::vector<std::uint32_t> near;
    for (int round = 0; round < 3; ++round) {
        std::vector<std::uint32_t> crossing = test.crossingVertices(suspects);
        if (crossing.empty()) return true;
        std::vector<bool> revert(mesh.vertexCount(), false);
        for (std::uint32_t v : crossing) revert[v] = true;
        for (int ring = 0; ring < 2; ++ring) {
            std::vector<bool> grown = revert;
            for (const io::Triangle& t : mesh.triangles)
                if (revert[t[0]] || revert[t[1]] || revert[t[2]]) grown[t[0]] = grown[t[1]] = grown[t[2]] = true;
            revert.swap(grown);
        }
        for (std::uint32_t v = 0; v < revert.size(); ++v)
            if (revert[v]) mesh.positions[v] = contoured[v], test.move(v, contoured[v]);
        near = trianglesNear(mesh, revert, voxel);
        suspects = &near;
    }
    mesh.positions = contoured;
    return false;
}

namespace {

struct ParticleList {
    const std::vector<io::Vec3f>* points;
    double radius;
    using PosType = openvdb::Vec3R;
    std::size_t size() const { return points->size(); }
    void getPos(std::size_t i, openvdb::Vec3R& p) const {
        p = openvdb::Vec3R((*points)[i][0], (*points)[i][1], (*points)[i][2]);
    }
    void getPosRad(std::size_t i, openvdb::Vec3R& p, openvdb::Real& r) const { getPos(i, p), r = radius; }
};

/// phi = distance to the scan minus r: negative in a shell of half thickness r around it.
openvdb::FloatGrid::Ptr dilatedShell(const io::Mesh& scan, double voxel, double r, float bandVoxels) {
    auto transform = openvdb::math::Transform::createLinearTransform(voxel);
    if (scan.triangles.empty()) {
        auto grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, bandVoxels);
        openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid);
        raster.setRmin(1.0);
        raster.rasterizeSpheres(ParticleList{&scan.positions, r});
        raster.finalize();
        return grid;
    }
    std::vector<openvdb::Vec3s> indexPoints;
    for (const io::Vec3f& p : scan.positions) indexPoints.emplace_back(transform->worldToIndex(geometry::toVec3d(p)));
    std::vector<openvdb::Vec3I> triangles;
    for (const io::Triangle& t : scan.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(indexPoints, triangles);
    auto grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *transform, bandVoxels, bandVoxels,
                                                                 openvdb::tools::UNSIGNED_DISTANCE_FIELD);
    const float shift = float(r);
    for (auto it = grid->beginValueOn(); it; ++it) it.setValue(*it - shift);
    grid->tree().root().setBackground(float(bandVoxels * voxel) - shift, true);
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    return grid;
}

/// Seals the lowest openings (soles on a removed floor): a slab [zmin - thickness, zmin] under
/// the columns within `reach` of a scan point less than `reach` above the lowest one.
void addBottomSlab(openvdb::FloatGrid& shell, const io::Mesh& scan, double voxel, double reach, double thickness) {
    float zmin = INFINITY;
    for (const io::Vec3f& p : scan.positions) zmin = std::min(zmin, p[2]);
    std::set<std::pair<int, int>> columns;
    const int cells = int(std::ceil(reach / voxel));
    for (const io::Vec3f& p : scan.positions) {
        if (p[2] > zmin + reach) continue;
        int i = int(std::floor(p[0] / voxel)), j = int(std::floor(p[1] / voxel));
        for (int dj = -cells; dj <= cells; ++dj)
            for (int di = -cells; di <= cells; ++di)
                if (di * di + dj * dj <= cells * cells) columns.emplace(i + di, j + dj);
    }
    auto acc = shell.getAccessor();
    const int k0 = int(std::floor((zmin - thickness) / voxel)) - 3, k1 = int(std::ceil(zmin / voxel)) + 3;
    for (const auto& [i, j] : columns)
        for (int k = k0; k <= k1; ++k) {
            double z = k * voxel;
            float slab = float(std::max(z - zmin, (zmin - thickness) - z));
            Coord ijk(i, j, k);
            if (slab < acc.getValue(ijk)) acc.setValue(ijk, slab);
        }
}

/// The outward-wound closed components of a shell surface (its inner walls wind inward).
io::Mesh outerSurfaces(const io::Mesh& shellSurface) {
    std::uint32_t count = 0;
    std::vector<std::uint32_t> component = geometry::vertexComponents(shellSurface, &count);
    std::vector<std::vector<std::uint32_t>> trianglesOf(count);
    for (std::uint32_t t = 0; t < shellSurface.triangleCount(); ++t)
        trianglesOf[component[shellSurface.triangles[t][0]]].push_back(t);
    std::vector<bool> keepT(shellSurface.triangleCount(), false);
    for (const auto& tris : trianglesOf)
        if (signedVolume(shellSurface, tris) > 0)
            for (std::uint32_t t : tris) keepT[t] = true;
    return geometry::compactMesh(shellSurface, std::vector<bool>(shellSurface.vertexCount(), true), keepT, true);
}

/// Points every `spacing` m (at most one per cell of that size) along the scan's exposed rims:
/// boundary edges with no surface beyond them. An edge is covered when the scan lies within
/// seam/8 of the point seam/4 beyond its midpoint (in its triangle's plane, away from the
/// triangle): a rim of an overlapping patch lies on the patch beneath it, a slit is narrower than
/// the seam closing bridges. A hole's rim faces empty space. (A test for another component beside
/// the rim was tried and dropped: heads that see the same silhouette end their patches at the same
/// place, and such rims, each beside the other's patch, border a hole.)
struct RimPoints {
    std::vector<io::Vec3f> positions; ///< m
    std::vector<io::Vec3f> outward;   ///< unit: the rim triangle's normal (the scan is wound outward)
};

RimPoints exposedRims(const io::Mesh& scan, double seam, double spacing) {
    struct Rim {
        openvdb::Vec3d a, b, away, normal; ///< m; `away` and `normal` unit
    };
    const geometry::EdgeUses uses = geometry::countEdgeUses(scan.triangles);
    auto at = [&](std::uint32_t v) { return geometry::toVec3d(scan.positions[v]); };
    std::vector<Rim> open;
    for (const io::Triangle& t : scan.triangles)
        for (int i = 0; i < 3; ++i) {
            auto found = uses.find(geometry::triangleEdgeKey(t, i));
            if (found == uses.end() || found->second != 1) continue;
            const openvdb::Vec3d a = at(t[i]), b = at(t[(i + 1) % 3]), ab = b - a;
            const openvdb::Vec3d away =
                ab.cross(ab.cross(at(t[(i + 2) % 3]) - a)); // perpendicular to ab, away from the third corner
            const double length = away.length(); // |ab|^2 times a distance: Vec3d::normalize's 1e-7 is too coarse
            const openvdb::Vec3d normal = ab.cross(at(t[(i + 2) % 3]) - a);
            if (length > 0) open.push_back({a, b, away / length, normal / std::max(normal.length(), 1e-30)});
        }
    // 32 nearest vertices: a patch 1 mm over the skin has its vertices among the rim's own.
    const geometry::SurfaceDistance surface(scan, 32);
    std::vector<io::Vec3f> beyond;
    for (const Rim& r : open) {
        const openvdb::Vec3d p = 0.5 * (r.a + r.b) + (seam / 4) * r.away;
        beyond.push_back(geometry::toVec3f(p));
    }
    const std::vector<double> distance = surface.distances(beyond);
    std::vector<Rim> exposed;
    for (std::size_t i = 0; i < open.size(); ++i)
        if (distance[i] > seam / 8) exposed.push_back(open[i]);
    open.swap(exposed);
    std::unordered_set<std::uint64_t> cells;
    RimPoints rims;
    for (const Rim& r : open) {
        const int steps = std::max(1, int(std::ceil((r.b - r.a).length() / spacing)));
        for (int k = 0; k <= steps; ++k) {
            const openvdb::Vec3d p = r.a + (double(k) / steps) * (r.b - r.a);
            const auto cell = [&](int axis) {
                return std::uint64_t(std::int64_t(std::floor(p[axis] / spacing)) & 0x1fffff);
            };
            if (cells.insert(cell(0) | cell(1) << 21 | cell(2) << 42).second) {
                rims.positions.push_back(geometry::toVec3f(p));
                rims.outward.push_back(geometry::toVec3f(r.normal));
            }
        }
    }
    return rims;
}

/// The skin's shape at each rim point, to continue it across the hole: a Monge patch fitted to
/// the scan's vertices (`thinned`: one per voxel, with their normals) nearest the rim point that
/// face its way (within 60 degrees: a limb across a gap faces the other way). Where no patch fits,
/// the rim triangle's plane.
std::vector<MongePatch> rimPatches(const OrientedPoints& thinned, const RimPoints& rims) {
    const geometry::PointIndex index(thinned.points);
    constexpr std::size_t candidates = 96, used = 48; // about 2.5 cm of skin on one side at 4 mm
    std::vector<MongePatch> patches(rims.positions.size());
    tbb::parallel_for(std::size_t(0), patches.size(), [&](std::size_t i) {
        const io::Vec3f& at = rims.positions[i];
        const io::Vec3f& outward = rims.outward[i];
        std::array<std::uint32_t, candidates> near{};
        std::array<float, candidates> squared{};
        const std::size_t found = index.nearest(at, candidates, near.data(), squared.data());
        std::vector<io::Vec3f> points{at};
        for (std::size_t k = 0; k < found && points.size() <= used; ++k)
            if (geometry::toVec3d(thinned.normals[near[k]]).dot(geometry::toVec3d(outward)) > 0.5)
                points.push_back(thinned.points[near[k]]);
        if (auto fitted = fitMongePatch(points, outward)) {
            patches[i] = *fitted;
            return;
        }
        const openvdb::Vec3d n = geometry::toVec3d(outward);
        openvdb::Vec3d d1 = n.cross(std::abs(n[0]) < 0.9 ? openvdb::Vec3d(1, 0, 0) : openvdb::Vec3d(0, 1, 0));
        d1.normalize();
        MongePatch plane;
        plane.origin = at, plane.normal = outward;
        plane.d1 = geometry::toVec3f(d1), plane.d2 = geometry::toVec3f(n.cross(d1));
        patches[i] = plane;
    });
    return patches;
}

/// The hole plugs, as a surface: the part of the closed solid {closed < -depth} within `reach` m
/// of a rim point, at most `slack` m farther from the rims than from the scan (`shell`: the
/// scan's unsigned distance minus `shellRadius`), and under the skin's continuation across the
/// hole (the nearest rim point's patch, when `patches` is given). A hole's opening is nearest to
/// its own rim; a gap beside it, which the closing bridged too, is nearer to the skin across it or
/// lies beyond the rim's skin continued, so it stays open.
io::Mesh holePlugs(const openvdb::FloatGrid& closed, double depth, const openvdb::FloatGrid& shell, double shellRadius,
                   const std::vector<io::Vec3f>& rims, const std::vector<MongePatch>* patches, double reach,
                   double slack) {
    const double voxel = closed.voxelSize()[0];
    // Every voxel within reach of a rim is evaluated: the balls' level set, its inside filled.
    auto balls = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, 3.0f);
    openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*balls);
    raster.setRmin(1.0);
    raster.rasterizeSpheres(ParticleList{&rims, reach});
    raster.finalize();
    openvdb::tools::signedFloodFill(balls->tree());
    openvdb::FloatGrid::Ptr plug = balls->deepCopy();
    plug->tree().topologyUnion(openvdb::tools::sdfInteriorMask(*balls)->tree());
    plug->tree().voxelizeActiveTiles();
    const geometry::PointIndex nearestRim(rims);
    openvdb::tree::LeafManager<openvdb::FloatTree> leaves(plug->tree());
    // The intersection of the three regions is the largest of their signed values.
    leaves.foreach ([&](openvdb::FloatTree::LeafNodeType& leaf, std::size_t) {
        auto closedAt = closed.getConstAccessor();
        auto shellAt = shell.getConstAccessor();
        for (auto it = leaf.beginValueOn(); it; ++it) {
            const openvdb::Coord ijk = it.getCoord();
            const openvdb::Vec3d p = plug->indexToWorld(ijk);
            std::uint32_t index = 0;
            float squared = 0;
            nearestRim.nearest(geometry::toVec3f(p), 1, &index, &squared);
            const double toRim = std::sqrt(double(squared)), toScan = shellAt.getValue(ijk) + shellRadius;
            const double underSkin = patches ? (*patches)[index].heightAbove(geometry::toVec3f(p)) : -INFINITY;
            it.setValue(
                float(std::max({toRim - reach, closedAt.getValue(ijk) + depth, toRim - toScan - slack, underSkin})));
        }
    });
    return vdb::fromSoup(vdb::signedDistanceToMesh(*plug, 0.0, 0.0));
}

/// Closed surfaces of the shell's outside, eroded by `depth` m: the outer boundary of {shell < 0},
/// its signed distance, contoured `depth` further in.
io::Mesh erodedOuterSurface(const openvdb::FloatGrid& shell, double depth, double adaptivity, float exteriorBand) {
    const double voxel = shell.voxelSize()[0];
    io::Mesh outer = outerSurfaces(vdb::fromSoup(vdb::signedDistanceToMesh(shell, 0.0, 0.0)));
    if (outer.triangles.empty()) throw RemeshError("the dilated scan has no outer surface");
    auto sdf = vdb::meshToSignedDistance(vdb::toSoup(outer), voxel, exteriorBand, depth / voxel + 3);
    return dropUnused(vdb::fromSoup(vdb::signedDistanceToMesh(*sdf, -depth, adaptivity)));
}

double meshArea(const io::Mesh& m) {
    double a = 0;
    for (const io::Triangle& t : m.triangles) a += geometry::triangleArea(m, t);
    return a;
}

/// Why `closed` is no closing of `scan` (a hole wider than holeSize left open), or empty.
std::string openHoleProblem(const io::Mesh& closed, const io::Mesh& scan, const ClosingOptions& o) {
    // A hole wider than holeSize leaves a sheet: eroded, it vanishes or comes back two-sided.
    // Pieces under two voxels across are contouring blobs (twelve triangles beside the soles of
    // the peers' denser MakeHuman scan), not fragments of a sheet; finishSurface trims them. So
    // are flat slivers two voxels long but not wide (12-38 vertices beside the fingertips of the
    // virtual scanner's MakeHuman scan, where the scan lacks the hand's outer side).
    const double scanArea = scan.triangles.empty() ? 0 : meshArea(scan), closedArea = meshArea(closed);
    std::uint32_t count = 0;
    const std::vector<std::uint32_t> component = geometry::vertexComponents(closed, &count);
    const std::vector<bool> resolved = piecesAtLeast(closed, component, count, 2 * o.voxel, 2);
    std::vector<double> area(count, 0.0);
    for (const io::Triangle& t : closed.triangles)
        if (resolved[component[t[0]]]) area[component[t[0]]] += geometry::triangleArea(closed, t);
    const double resolvedArea = std::accumulate(area.begin(), area.end(), 0.0);
    const double largest = area.empty() ? 0.0 : *std::max_element(area.begin(), area.end());
    const auto pieces = std::count(resolved.begin(), resolved.end(), true);
    // A body with a fingertip or toe the closing cut off (a 42-vertex piece beside the hand of a
    // virtual scan) is not a hole left open: the largest piece holds nearly all the area.
    if (!(largest >= 0.98 * resolvedArea && largest > 0) || (scanArea > 0 && closedArea > 1.8 * scanArea))
        return fmt::format(
            "a hole wider than hole_size = {} m stays open (closing leaves {} pieces over two voxels across, "
            "the largest {:.0f}% of their area; {:.3g} m^2 against the scan's {:.3g} m^2, not one solid): "
            "raise hole_size or use remesh.poisson",
            o.holeSize, pieces, resolvedArea > 0 ? 100 * largest / resolvedArea : 0.0, closedArea, scanArea);
    return {};
}

/// How far the scan's skin (its vertices thinned to one per voxel) lies from a sealed surface: the
/// 95th percentile of their distances, m. A seam closing that leaks into the body leaves the skin
/// behind: the dilated skin's inner wall joins the outer one through the crack, the shell erodes
/// to its own middle, and pockets of it open under the skin (the default virtual scan at a 1.2 cm
/// seam: p95 6.1 mm, 45% of the surface fill; held seals of the validation scans 1.1-1.3 mm).
double skinP95(const io::Mesh& closed, const std::vector<io::Vec3f>& skin) {
    return summarizeDistances(geometry::SurfaceDistance(closed).distances(skin)).p95;
}

} // namespace

io::Mesh closeByLevelSet(const io::Mesh& scan, const ClosingOptions& o, const Progress& progress,
                         SealingReport* sealing) {
    auto report = [&](double f, const char* what) {
        if (progress) progress(f, what);
    };
    if (scan.positions.empty()) throw RemeshError("the scan is empty");
    if (!(o.voxel > 0) || !(o.holeSize > 2 * o.voxel))
        throw RemeshError(fmt::format("hole_size ({} m) must exceed two voxels ({} m)", o.holeSize, 2 * o.voxel));
    if (o.seamSize != 0 && !(o.seamSize >= 2 * o.voxel))
        throw RemeshError(
            fmt::format("seam_size ({} m) must be 0 or at least two voxels ({} m)", o.seamSize, 2 * o.voxel));
    io::Vec3f lo = scan.positions.front(), hi = lo;
    for (const io::Vec3f& p : scan.positions)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    const double r = o.holeSize / 2;
    const float band = float(r / o.voxel + 3);
    // The band around the bounding box's surface bounds the active voxels from above.
    double ex = hi[0] - lo[0] + 2 * r, ey = hi[1] - lo[1] + 2 * r, ez = hi[2] - lo[2] + 2 * r;
    double estimate = 2 * (ex * ey + ey * ez + ez * ex) / (o.voxel * o.voxel) * 2 * band;
    if (estimate > double(o.maxVoxels))
        throw RemeshError(fmt::format(
            "the scan ({:.3g} x {:.3g} x {:.3g} m) would need about {:.3g} voxels at {} m, over the bound of {}: "
            "wrong units, or a larger voxel",
            hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], estimate, o.voxel, double(o.maxVoxels)));
    report(0.0, "dilation");
    openvdb::FloatGrid::Ptr shell = dilatedShell(scan, o.voxel, r, band);
    if (o.closeBottom) addBottomSlab(*shell, scan, o.voxel, r, r);
    report(0.3, "outer surface");
    io::Mesh outer = outerSurfaces(vdb::fromSoup(vdb::signedDistanceToMesh(*shell, 0.0, 0.0)));
    if (outer.triangles.empty()) throw RemeshError("the dilated scan has no outer surface");
    // Erosion: the outer surface's signed distance, contoured r further in.
    report(0.35, "erosion");
    openvdb::FloatGrid::Ptr sdf = vdb::meshToSignedDistance(vdb::toSoup(outer), o.voxel, 3.0, band);
    io::Mesh closed;
    if (scan.triangles.empty() || !(o.seamSize > 0)) {
        closed = dropUnused(vdb::fromSoup(vdb::signedDistanceToMesh(*sdf, -r, o.adaptivity)));
    } else {
        // The closing bridged the gaps between arm and trunk and between the thighs too. Keep
        // only its plugs in the holes (near exposed rims), add them to the scan, and close that
        // again at the seam size, which bridges nothing wider.
        report(0.5, "hole plugs");
        const RimPoints rims = exposedRims(scan, o.seamSize, o.voxel);
        const OrientedPoints thinned =
            thinOnGrid(OrientedPoints{scan.positions, geometry::vertexNormals(scan)}, o.voxel);
        const std::vector<MongePatch> patches = rimPatches(thinned, rims);
        // Where a plug cut off at the skin's continuation leaves a crack wider than the seam, the
        // sealing leaks and the body comes back hollow. The plugs are then the closing's whole
        // solid near the rims (remesh.vdb 6: they may bridge a gap beside a hole). Where both
        // leak, the seam widens by half each time up to the hole size, the cut plugs tried first
        // at each. A seal leaks too where it closes the holes but leaves the skin behind (skinP95
        // over half a voxel): a wider seam can hide a leak (s27's cut plugs held at 1.8 cm with
        // their skin eroded to fragments, p95 14.8 mm). Where every seal leaves the skin behind,
        // the one nearest it stands, reported as such.
        std::optional<io::Mesh> sealedWith[2]; // scan and plugs: [0] cut at the skin, [1] whole
        auto sealedScan = [&](int whole) -> const io::Mesh& {
            if (!sealedWith[whole]) {
                io::Mesh sealed;
                sealed.positions = scan.positions;
                sealed.triangles = scan.triangles;
                const io::Mesh plugs = rims.positions.empty()
                                           ? io::Mesh{}
                                           : holePlugs(*sdf, r, *shell, r, rims.positions, whole ? nullptr : &patches,
                                                       r + o.voxel, 2 * o.voxel);
                const auto base = std::uint32_t(sealed.positions.size());
                sealed.positions.insert(sealed.positions.end(), plugs.positions.begin(), plugs.positions.end());
                for (const io::Triangle& t : plugs.triangles)
                    sealed.triangles.push_back({base + t[0], base + t[1], base + t[2]});
                sealedWith[whole] = std::move(sealed);
            }
            return *sealedWith[whole];
        };
        std::string firstProblem;
        std::optional<std::pair<io::Mesh, SealingReport>> nearest;
        for (double seam = o.seamSize;; seam = std::min(1.5 * seam, o.holeSize)) {
            for (int whole : {0, 1}) {
                if (!whole && rims.positions.empty()) continue; // no plug to cut: the same sealing twice
                report(0.6, "sealing");
                const double sr = seam / 2;
                openvdb::FloatGrid::Ptr seal = dilatedShell(sealedScan(whole), o.voxel, sr, float(sr / o.voxel + 3));
                if (o.closeBottom) addBottomSlab(*seal, scan, o.voxel, r, sr);
                closed = erodedOuterSurface(*seal, sr, o.adaptivity, 3.0f);
                if (std::string problem = openHoleProblem(closed, scan, o); !problem.empty()) {
                    if (firstProblem.empty()) firstProblem = std::move(problem);
                    continue;
                }
                const SealingReport held{seam, !whole || rims.positions.empty(), skinP95(closed, thinned.points)};
                if (held.skinP95 <= o.voxel / 2) {
                    if (sealing) *sealing = held;
                    return closed;
                }
                if (!nearest || held.skinP95 < nearest->second.skinP95) nearest.emplace(std::move(closed), held);
            }
            if (seam >= o.holeSize) break;
        }
        if (nearest) {
            if (sealing) *sealing = nearest->second;
            return std::move(nearest->first);
        }
        throw RemeshError(firstProblem);
    }
    report(0.85, "checking the closing");
    if (const std::string problem = openHoleProblem(closed, scan, o); !problem.empty()) throw RemeshError(problem);
    return closed;
}

} // namespace soma::remesh
