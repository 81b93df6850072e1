#include "nodes/clean/scan_cleaning.h"
#include "geometry/constants.h"
#include "nodes/clean/orientation.h"

#include "io/mesh_io.h"
#include "geometry/mesh_topology.h"
#include "geometry/mesh_geometry.h"
#include "geometry/point_index.h"
#include "geometry/surface_distance.h"
#include "geometry/vec3.h"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <unordered_map>

namespace soma::clean {

namespace {

using soma::geometry::kPi;

double length(const io::Vec3f& a, const io::Vec3f& b) {
    double dx = double(a[0]) - b[0], dy = double(a[1]) - b[1], dz = double(a[2]) - b[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

/// Removes the marked vertices (and their triangles) and the marked triangles; records the step.
io::Mesh removeMarked(const io::Mesh& mesh, const std::vector<bool>& dropVertex, const std::vector<bool>& dropTriangle,
                      CleanStep& step) {
    std::vector<bool> keepV(mesh.vertexCount()), keepT(mesh.triangleCount());
    for (std::size_t v = 0; v < keepV.size(); ++v) keepV[v] = !dropVertex[v], step.vertices += dropVertex[v];
    for (std::size_t t = 0; t < keepT.size(); ++t) {
        const io::Triangle& tri = mesh.triangles[t];
        keepT[t] = !dropTriangle[t] && keepV[tri[0]] && keepV[tri[1]] && keepV[tri[2]];
        if (!keepT[t]) ++step.triangles, step.area += triangleArea(mesh, tri);
    }
    return geometry::compactMesh(mesh, keepV, keepT, false);
}

io::Mesh removeVertices(const io::Mesh& mesh, const std::vector<bool>& drop, CleanStep& step) {
    return removeMarked(mesh, drop, std::vector<bool>(mesh.triangleCount(), false), step);
}

io::Mesh removeTriangles(const io::Mesh& mesh, const std::vector<bool>& drop, CleanStep& step) {
    return removeMarked(mesh, std::vector<bool>(mesh.vertexCount(), false), drop, step);
}

/// Replaces every index by its representative and drops the vertices that are not their own.
io::Mesh mergeVertices(const io::Mesh& mesh, const std::vector<std::uint32_t>& representative) {
    io::Mesh merged = mesh;
    for (io::Triangle& t : merged.triangles)
        for (std::uint32_t& v : t) v = representative[v];
    std::vector<bool> keep(mesh.vertexCount());
    for (std::size_t v = 0; v < keep.size(); ++v) keep[v] = representative[v] == v;
    return geometry::compactMesh(merged, keep, std::vector<bool>(mesh.triangleCount(), true), false);
}

// --- 1. weld ---------------------------------------------------------------------------------

io::Mesh weldVertices(const io::Mesh& mesh, double tolerance, CleanStep& step) {
    // Cells twice the tolerance: a vertex's partners lie in its own cell or, on each axis, in the
    // neighbour on its nearer side, so 8 cells are searched, not 27. Each cell chains its
    // representatives (vertices kept as their own) in index order.
    const double cell = tolerance > 0 ? 2 * tolerance : 1e-6; // tolerance 0: exact duplicates only
    auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
        return std::uint64_t(x & 0x1fffff) << 42 | std::uint64_t(y & 0x1fffff) << 21 | std::uint64_t(z & 0x1fffff);
    };
    std::unordered_map<std::uint64_t, std::uint32_t> firstInCell;
    firstInCell.reserve(mesh.vertexCount());
    std::vector<std::uint32_t> nextInCell(mesh.vertexCount(), UINT32_MAX), representative(mesh.vertexCount());
    for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        const io::Vec3f& p = mesh.positions[v];
        std::int64_t c[3], side[3];
        for (int k = 0; k < 3; ++k) {
            double x = p[k] / cell;
            c[k] = static_cast<std::int64_t>(std::floor(x));
            side[k] = x - double(c[k]) < 0.5 ? -1 : 1;
        }
        representative[v] = v; // the lowest-index representative within tolerance, if any
        for (int corner = 0; corner < 8; ++corner) {
            auto it = firstInCell.find(
                key(c[0] + (corner & 1) * side[0], c[1] + (corner >> 1 & 1) * side[1], c[2] + (corner >> 2) * side[2]));
            if (it == firstInCell.end()) continue;
            for (std::uint32_t u = it->second; u != UINT32_MAX && u < representative[v]; u = nextInCell[u])
                if (length(p, mesh.positions[u]) <= tolerance) representative[v] = u;
        }
        if (representative[v] != v) {
            ++step.vertices;
            continue;
        }
        auto [it, inserted] = firstInCell.try_emplace(key(c[0], c[1], c[2]), v);
        if (!inserted) {
            std::uint32_t last = it->second;
            while (nextInCell[last] != UINT32_MAX) last = nextInCell[last];
            nextInCell[last] = v;
        }
    }
    step.note = "merged into a coincident vertex";
    return step.vertices ? mergeVertices(mesh, representative) : mesh;
}

// --- 2. degenerate and needle triangles -----------------------------------------------------------

bool isDegenerate(const io::Mesh& mesh, const io::Triangle& t, double minArea) {
    return t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || triangleArea(mesh, t) < minArea;
}

io::Mesh collapseNeedles(const io::Mesh& mesh, double ratio, std::size_t& collapsed) {
    std::vector<std::uint32_t> representative(mesh.vertexCount());
    std::iota(representative.begin(), representative.end(), 0u);
    std::vector<bool> touched(mesh.vertexCount(), false);
    io::Mesh moved = mesh;
    for (const io::Triangle& t : mesh.triangles) {
        double e[3];
        for (int i = 0; i < 3; ++i) e[i] = length(mesh.positions[t[i]], mesh.positions[t[(i + 1) % 3]]);
        int shortest = int(std::min_element(e, e + 3) - e);
        double longest = *std::max_element(e, e + 3);
        std::uint32_t a = t[shortest], b = t[(shortest + 1) % 3];
        // One collapse per vertex and pass, so chains of needles do not drift.
        if (!(e[shortest] < ratio * longest) || touched[a] || touched[b] || a == b) continue;
        touched[a] = touched[b] = true;
        representative[b] = a;
        for (int k = 0; k < 3; ++k) moved.positions[a][k] = 0.5f * (mesh.positions[a][k] + mesh.positions[b][k]);
        ++collapsed;
    }
    return collapsed ? mergeVertices(moved, representative) : mesh;
}

io::Mesh removeDegenerate(const io::Mesh& mesh, const CleanOptions& o, CleanStep& step) {
    std::size_t collapsed = 0;
    io::Mesh out = collapseNeedles(mesh, o.needleRatio, collapsed);
    step.vertices = collapsed;
    std::vector<bool> drop(out.triangleCount(), false);
    std::size_t caps = 0;
    for (std::size_t t = 0; t < out.triangleCount(); ++t) {
        const io::Triangle& tri = out.triangles[t];
        if (isDegenerate(out, tri, o.minTriangleArea)) {
            drop[t] = true;
            continue;
        }
        double longest = 0;
        for (int i = 0; i < 3; ++i)
            longest = std::max(longest, length(out.positions[tri[i]], out.positions[tri[(i + 1) % 3]]));
        // A cap has no short edge but a vanishing height over its longest one.
        if (2 * triangleArea(out, tri) / longest < o.needleRatio * longest) drop[t] = true, ++caps;
    }
    CleanStep removed;
    out = removeTriangles(out, drop, removed);
    step.triangles = removed.triangles, step.area = removed.area;
    step.note = std::to_string(collapsed) + " needle edges collapsed (vertices merged), " + std::to_string(caps) +
                " caps removed";
    return out;
}

// --- 3. duplicate triangles ---------------------------------------------------------------------

io::Mesh removeDuplicateTriangles(const io::Mesh& mesh, CleanStep& step) {
    std::map<std::array<std::uint32_t, 3>, std::uint32_t> seen;
    std::vector<bool> drop(mesh.triangleCount(), false);
    for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t) {
        std::array<std::uint32_t, 3> sorted = mesh.triangles[t];
        std::sort(sorted.begin(), sorted.end());
        drop[t] = !seen.emplace(sorted, t).second;
    }
    step.note = "same three vertices as another triangle";
    return removeTriangles(mesh, drop, step);
}

// --- 4. non-manifold edges --------------------------------------------------------------------

io::Mesh removeNonManifoldEdges(const io::Mesh& mesh, CleanStep& step) {
    geometry::EdgeUses uses = geometry::countEdgeUses(mesh.triangles);
    std::vector<std::uint32_t> suspects;
    for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t)
        for (int i = 0; i < 3; ++i)
            if (uses[geometry::triangleEdgeKey(mesh.triangles[t], i)] > 2) {
                suspects.push_back(t);
                break;
            }
    // Skin triangles have manifold neighbours across their other edges, fins and flaps do not:
    // accept the best connected first, larger first among equals.
    auto connected = [&](std::uint32_t t) {
        int n = 0;
        for (int i = 0; i < 3; ++i) n += uses[geometry::triangleEdgeKey(mesh.triangles[t], i)] == 2;
        return n;
    };
    std::sort(suspects.begin(), suspects.end(), [&](std::uint32_t a, std::uint32_t b) {
        int ca = connected(a), cb = connected(b);
        if (ca != cb) return ca > cb;
        return triangleArea(mesh, mesh.triangles[a]) > triangleArea(mesh, mesh.triangles[b]);
    });
    step.note = "triangles beyond two on an edge (the least connected go)";
    if (suspects.empty()) return mesh;
    // The uses of the triangles that are not suspects: all uses less the suspects' own.
    geometry::EdgeUses& accepted = uses;
    for (std::uint32_t t : suspects)
        for (int i = 0; i < 3; ++i) --accepted[geometry::triangleEdgeKey(mesh.triangles[t], i)];
    std::vector<bool> drop(mesh.triangleCount(), false);
    for (std::uint32_t t : suspects) {
        const io::Triangle& tri = mesh.triangles[t];
        bool fits = true;
        for (int i = 0; i < 3; ++i) fits = fits && accepted[geometry::triangleEdgeKey(tri, i)] < 2;
        if (!fits) {
            drop[t] = true;
            continue;
        }
        for (int i = 0; i < 3; ++i) ++accepted[geometry::triangleEdgeKey(tri, i)];
    }
    return removeTriangles(mesh, drop, step);
}

// --- 5. floor -------------------------------------------------------------------------------

struct Plane {
    Eigen::Vector3d n{0, 0, 1};
    double d = 0;
    double signedDistance(const io::Vec3f& p) const { return n.x() * p[0] + n.y() * p[1] + n.z() * p[2] + d; }
};

Plane fitPlane(const std::vector<io::Vec3f>& points, const std::vector<std::uint32_t>& ids) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::uint32_t i : ids) mean += geometry::toEigen(points[i]);
    mean /= double(ids.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::uint32_t i : ids) {
        Eigen::Vector3d q = geometry::toEigen(points[i]) - mean;
        cov += q * q.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Plane plane;
    plane.n = eig.eigenvectors().col(0);
    if (plane.n.z() < 0) plane.n = -plane.n;
    plane.d = -plane.n.dot(mean);
    return plane;
}

std::vector<std::uint32_t> planeInliers(const std::vector<io::Vec3f>& points,
                                        const std::vector<std::uint32_t>& candidates, const Plane& plane,
                                        double tolerance) {
    std::vector<std::uint32_t> inliers;
    for (std::uint32_t i : candidates)
        if (std::abs(plane.signedDistance(points[i])) <= tolerance) inliers.push_back(i);
    return inliers;
}

double horizontalArea(const std::vector<io::Vec3f>& points, const std::vector<std::uint32_t>& ids) {
    float lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (std::uint32_t i : ids)
        for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], points[i][k]), hi[k] = std::max(hi[k], points[i][k]);
    return ids.empty() ? 0.0 : double(hi[0] - lo[0]) * (hi[1] - lo[1]);
}

/// RANSAC over the floor-facing points of the bottom slab (all of its points without normals).
/// `component`: vertexComponents of a triangle mesh (empty for a cloud), `count` of them.
bool findFloor(const io::Mesh& mesh, const std::vector<io::Vec3f>& normals, const std::vector<std::uint32_t>& component,
               std::uint32_t count, const CleanOptions& o, Plane& floor) {
    std::vector<float> z;
    for (const io::Vec3f& p : mesh.positions) z.push_back(p[2]);
    // A low quantile, not the minimum, so a few outliers under the floor do not move the slab.
    std::size_t q = z.size() / 500;
    std::nth_element(z.begin(), z.begin() + q, z.end());
    double zLow = z[q] - o.floorTolerance;
    double cosTilt = std::cos(o.floorMaxTiltDeg * kPi / 180);
    // Up-facing points of the slab, and down-facing ones of pieces that lie in the slab entirely:
    // an exported floor patch may be wound downward, but the soles of a closed body must not make
    // a floor of themselves.
    std::vector<char> inSlab(count, 1);
    for (std::uint32_t v = 0; v < component.size(); ++v)
        if (mesh.positions[v][2] > zLow + o.floorSearchHeight) inSlab[component[v]] = 0;
    std::vector<std::uint32_t> candidates;
    for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        if (mesh.positions[v][2] > zLow + o.floorSearchHeight) continue;
        const bool facing = normals.empty() || normals[v][2] >= cosTilt ||
                            (normals[v][2] <= -cosTilt && !component.empty() && inSlab[component[v]]);
        if (facing) candidates.push_back(v);
    }
    if (candidates.size() < std::max<std::size_t>(o.floorMinPoints, 3)) return false;
    std::mt19937 rng(o.seed);
    std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
    std::vector<std::uint32_t> best;
    for (int iteration = 0; iteration < 256; ++iteration) {
        std::vector<std::uint32_t> sample = {candidates[pick(rng)], candidates[pick(rng)], candidates[pick(rng)]};
        const auto& p = mesh.positions;
        Eigen::Vector3d a = geometry::toEigen(p[sample[0]]), b = geometry::toEigen(p[sample[1]]),
                        c = geometry::toEigen(p[sample[2]]);
        Eigen::Vector3d n = (b - a).cross(c - a);
        if (!(n.norm() > 1e-12)) continue;
        n.normalize();
        if (std::abs(n.z()) < cosTilt) continue;
        Plane plane{n.z() < 0 ? -n : n, 0};
        plane.d = -plane.n.dot(a);
        std::vector<std::uint32_t> inliers = planeInliers(mesh.positions, candidates, plane, o.floorTolerance);
        if (inliers.size() > best.size()) best.swap(inliers);
    }
    if (best.size() < o.floorMinPoints) return false;
    floor = fitPlane(mesh.positions, best); // least squares on the consensus set
    best = planeInliers(mesh.positions, candidates, floor, o.floorTolerance);
    return best.size() >= o.floorMinPoints && std::abs(floor.n.z()) >= cosTilt &&
           horizontalArea(mesh.positions, best) >= o.floorMinArea;
}

io::Mesh removeFloor(const io::Mesh& mesh, const CleanOptions& o, CleanStep& step, CleanResult& result) {
    std::vector<io::Vec3f> normals = !mesh.triangles.empty() ? geometry::vertexNormals(mesh) : mesh.normals;
    std::uint32_t count = 0;
    const std::vector<std::uint32_t> component =
        !mesh.triangles.empty() ? geometry::vertexComponents(mesh, &count) : std::vector<std::uint32_t>{};
    Plane floor;
    if (!findFloor(mesh, normals, component, count, o, floor)) {
        step.note = "no floor found (nothing removed)";
        return mesh;
    }
    result.floorFound = true;
    result.floorPlane = {floor.n.x(), floor.n.y(), floor.n.z(), floor.d};
    // A piece that never rises off the floor plane is floor, whichever way it is wound; in a piece
    // that does (the body, or a floor welded to it), soles touch the floor but face down: keep them.
    std::vector<double> rise(count, -INFINITY);
    for (std::uint32_t v = 0; v < component.size(); ++v)
        rise[component[v]] = std::max(rise[component[v]], floor.signedDistance(mesh.positions[v]));
    std::vector<bool> drop(mesh.vertexCount(), false);
    for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        double s = floor.signedDistance(mesh.positions[v]);
        const bool flatPiece = !component.empty() && rise[component[v]] <= 3 * o.floorTolerance;
        bool facesDown = !normals.empty() && normals[v][2] < -0.5;
        drop[v] = s < -o.floorTolerance || (s <= o.floorTolerance && (flatPiece || !facesDown));
    }
    step.note = "plane z = " + std::to_string(-floor.d / floor.n.z()) + " m, tilt " +
                std::to_string(std::acos(std::min(1.0, floor.n.z())) * 180 / kPi) + " deg";
    return removeVertices(mesh, drop, step);
}

// --- 6. outliers ----------------------------------------------------------------------------

/// Median edge length of a mesh, or median nearest-point distance of a cloud (m).
double medianSpacing(const io::Mesh& mesh) {
    std::vector<float> d;
    if (!mesh.triangles.empty()) {
        for (const io::Triangle& t : mesh.triangles)
            for (int k = 0; k < 3; ++k)
                d.push_back(float(length(mesh.positions[t[k]], mesh.positions[t[(k + 1) % 3]])));
    } else if (mesh.vertexCount() > 1) {
        geometry::PointIndex index(mesh.positions);
        d.resize(mesh.vertexCount());
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, d.size(), 1024),
                          [&](const tbb::blocked_range<std::size_t>& r) {
            std::uint32_t ids[2];
            float d2[2];
            for (std::size_t v = r.begin(); v != r.end(); ++v)
                d[v] = index.nearest(mesh.positions[v], 2, ids, d2) == 2 ? std::sqrt(d2[1]) : 0.f;
        });
    }
    if (d.empty()) return 0;
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    return d[d.size() / 2];
}

/// `after` if its step removed at most maxRemovedShare of `total` (area, or points of a cloud),
/// else `before` with the step emptied, its note saying why, and a warning.
io::Mesh guardRemoval(const io::Mesh& before, io::Mesh after, CleanStep& step, double total, const CleanOptions& o,
                      std::vector<std::string>& warnings) {
    const bool cloud = before.triangles.empty();
    const double removed = cloud ? double(step.vertices) : step.area;
    if (!(total > 0) || removed <= o.maxRemovedShare * total) return after;
    const std::string what = cloud ? fmt::format("{} of {} points", step.vertices, std::size_t(total))
                                   : fmt::format("{:.3g} m^2 of {:.3g} m^2", step.area, total);
    step.note = fmt::format("would remove {} ({:.1f}%, over max_removed_share {:.0f}%): nothing removed; ({})", what,
                            100 * removed / total, 100 * o.maxRemovedShare, step.note);
    warnings.push_back(step.step + ": " + step.note);
    step.vertices = step.triangles = 0, step.area = 0;
    return before;
}

io::Mesh removeOutliers(const io::Mesh& mesh, const CleanOptions& o, double outlierRadius, CleanStep& statistical,
                        CleanStep& radius, double total, std::vector<std::string>& warnings) {
    const std::size_t n = mesh.vertexCount();
    if (n < 2) return mesh;
    geometry::PointIndex index(mesh.positions);
    const std::size_t k = std::min(n, std::max(o.outlierNeighbours, o.radiusNeighbours) + 1); // +1: the point itself
    std::vector<double> meanDistance(n);
    std::vector<bool> lonely(n, false);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512), [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<std::uint32_t> ids(k);
        std::vector<float> d2(k);
        for (std::size_t v = r.begin(); v != r.end(); ++v) {
            std::size_t found = index.nearest(mesh.positions[v], k, ids.data(), d2.data());
            std::size_t kStat = std::min(found, o.outlierNeighbours + 1);
            double sum = 0;
            for (std::size_t i = 1; i < kStat; ++i) sum += std::sqrt(d2[i]);
            meanDistance[v] = kStat > 1 ? sum / double(kStat - 1) : 0;
            std::size_t within = 0;
            for (std::size_t i = 1; i < found; ++i) within += std::sqrt(d2[i]) <= outlierRadius;
            lonely[v] = within < o.radiusNeighbours;
        }
    });
    double mean = std::accumulate(meanDistance.begin(), meanDistance.end(), 0.0) / double(n), var = 0;
    for (double d : meanDistance) var += (d - mean) * (d - mean);
    double limit = mean + o.outlierSigma * std::sqrt(var / double(n));
    // In a triangle mesh the body's pieces (the largest component, and every component that is
    // not a fragment by min_component_fraction: patches an export left apart) are surface, and
    // their sparse parts (large triangles) are not outliers. The point tests are for stray
    // points and fragments.
    std::vector<bool> exempt(n, false);
    if (!mesh.triangles.empty()) {
        std::uint32_t count = 0;
        std::vector<std::uint32_t> component = geometry::vertexComponents(mesh, &count);
        std::vector<std::size_t> size(count, 0);
        for (std::uint32_t c : component) ++size[c];
        const double piece = o.minComponentFraction * double(*std::max_element(size.begin(), size.end()));
        for (std::size_t v = 0; v < n; ++v) exempt[v] = double(size[component[v]]) >= piece;
    }
    std::vector<bool> dropStat(n), dropRadius(n);
    for (std::size_t v = 0; v < n; ++v)
        dropStat[v] = !exempt[v] && meanDistance[v] > limit, dropRadius[v] = !exempt[v] && !dropStat[v] && lonely[v];
    statistical.note =
        "mean distance to " + std::to_string(o.outlierNeighbours) + " neighbours above " + std::to_string(limit) + " m";
    radius.note = fmt::format("fewer than {} neighbours within {:.4g} m{}", o.radiusNeighbours, outlierRadius,
                              o.outlierRadius > 0 ? ""
                                                  : fmt::format(" ({:g} x the median spacing, at least {:g} m)",
                                                                o.radiusSpacings, o.minOutlierRadius));
    io::Mesh out = guardRemoval(mesh, removeVertices(mesh, dropStat, statistical), statistical, total, o, warnings);
    const bool statKept = statistical.vertices == 0;
    std::vector<bool> keptRadius;
    for (std::size_t v = 0; v < n; ++v)
        if (statKept || !dropStat[v]) keptRadius.push_back(statKept ? !exempt[v] && lonely[v] : dropRadius[v]);
    return guardRemoval(out, removeVertices(out, keptRadius, radius), radius, total, o, warnings);
}

// --- 7, 8. doubled layers and small components --------------------------------------------------

io::Mesh removeLayersAndFragments(const io::Mesh& mesh, const CleanOptions& o, CleanStep& layers, CleanStep& fragments,
                                  double total, std::vector<std::string>& warnings) {
    std::uint32_t count = 0;
    std::vector<std::uint32_t> component = geometry::vertexComponents(mesh, &count);
    std::vector<std::size_t> size(count, 0);
    for (std::uint32_t c : component) ++size[c];
    std::uint32_t largest = std::uint32_t(std::max_element(size.begin(), size.end()) - size.begin());
    std::vector<bool> isLayer(count, false), isFragment(count, false), covered(mesh.vertexCount(), false);
    const double minSize = o.minComponentFraction * double(size[largest]);
    for (std::uint32_t c = 0; c < count; ++c) isFragment[c] = c != largest && double(size[c]) < minSize;
    // A fragment of a limb's size is a detached hand or foot (a sparse one has few vertices).
    std::vector<double> area(count, 0);
    for (const io::Triangle& t : mesh.triangles) area[component[t[0]]] += triangleArea(mesh, t);
    std::size_t limbs = 0;
    double largestLimb = 0;
    for (std::uint32_t c = 0; c < count; ++c)
        if (isFragment[c] && area[c] > o.maxFragmentShare * total)
            isFragment[c] = false, ++limbs, largestLimb = std::max(largestLimb, area[c]);
    if (limbs)
        warnings.push_back(
            fmt::format("small components: kept {} pieces of few vertices but more than {:g}% of the area each (up to "
                        "{:.3g} m^2): detached parts of the body?",
                        limbs, 100 * o.maxFragmentShare, largestLimb));
    std::vector<std::size_t> near(count, 0);
    if (!mesh.triangles.empty() && count > 1) {
        geometry::SurfaceDistance surface(mesh, 12);
        std::vector<char> isCovered(mesh.vertexCount(), 0); // not vector<bool>: written by many threads
        tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, mesh.vertexCount()),
                          [&](const tbb::blocked_range<std::uint32_t>& r) {
            for (std::uint32_t v = r.begin(); v != r.end(); ++v) {
                std::uint32_t c = component[v];
                if (c == largest || size[c] < 3) continue;
                // Near a larger component's surface (ties broken by id, so of two equal layers one stays).
                auto larger = [&](std::uint32_t t) {
                    std::uint32_t other = component[mesh.triangles[t][0]];
                    return other != c && (size[other] > size[c] || (size[other] == size[c] && other < c));
                };
                isCovered[v] = surface.nearest(mesh.positions[v], larger).distance <= o.layerDistance;
            }
        });
        for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v)
            covered[v] = isCovered[v], near[component[v]] += isCovered[v];
        for (std::uint32_t c = 0; c < count; ++c) isLayer[c] = c != largest && near[c] >= o.layerFraction * size[c];
    }
    // A layer loses the vertices that double a larger component, not its uncovered rest: scanner
    // patches overlap for the most part, and the rest of a patch can be the only view of a region
    // (the back of the head at the glabella's level, on some virtual scans). A rest too small to
    // be kept as a component goes with the layer.
    std::size_t layerCount = 0, fragmentCount = 0;
    std::vector<bool> dropLayer(mesh.vertexCount()), dropFragment;
    for (std::uint32_t c = 0; c < count; ++c) {
        layerCount += isLayer[c], fragmentCount += !isLayer[c] && isFragment[c];
        if (isLayer[c] && double(size[c] - near[c]) < minSize) near[c] = size[c]; // all of it goes
    }
    for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        std::uint32_t c = component[v];
        dropLayer[v] = isLayer[c] && (covered[v] || near[c] == size[c]);
    }
    for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v)
        if (!dropLayer[v]) dropFragment.push_back(isFragment[component[v]]);
    layers.note = std::to_string(layerCount) + " components within " + std::to_string(o.layerDistance) +
                  " m of a larger one (their doubling vertices)";
    fragments.note = std::to_string(fragmentCount) + " components below " + std::to_string(o.minComponentFraction) +
                     " of the largest";
    io::Mesh out = removeVertices(mesh, dropLayer, layers);
    return guardRemoval(out, removeVertices(out, dropFragment, fragments), fragments, total, o, warnings);
}

// --- 9. non-manifold vertices -------------------------------------------------------------------

io::Mesh splitNonManifoldVertices(const io::Mesh& mesh, CleanStep& step) {
    std::vector<std::vector<std::uint32_t>> around(mesh.vertexCount());
    for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t)
        for (std::uint32_t v : mesh.triangles[t]) around[v].push_back(t);
    io::Mesh out = mesh;
    for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        const std::vector<std::uint32_t>& fan = around[v];
        if (fan.size() < 2) continue;
        // Triangles around v are one fan when joined through edges (v, w).
        std::vector<std::size_t> group(fan.size());
        std::iota(group.begin(), group.end(), 0);
        std::function<std::size_t(std::size_t)> root = [&](std::size_t i) {
            return group[i] == i ? i : group[i] = root(group[i]);
        };
        for (std::size_t i = 0; i < fan.size(); ++i)
            for (std::size_t j = i + 1; j < fan.size(); ++j) {
                int shared = 0;
                for (std::uint32_t a : mesh.triangles[fan[i]])
                    for (std::uint32_t b : mesh.triangles[fan[j]]) shared += a == b && a != v;
                if (shared > 0) group[root(i)] = root(j);
            }
        std::map<std::size_t, std::uint32_t> copyOf;
        for (std::size_t i = 0; i < fan.size(); ++i) {
            std::size_t g = root(i);
            if (copyOf.empty()) copyOf[g] = v;
            if (!copyOf.count(g)) copyOf[g] = geometry::duplicateVertex(out, v), ++step.vertices;
            for (std::uint32_t& u : out.triangles[fan[i]])
                if (u == v) u = copyOf[g];
        }
    }
    step.note = "vertices added: one copy per extra triangle fan (nothing removed)";
    return out;
}

// --- 10. denoising -------------------------------------------------------------------------------

/// Bilateral mesh denoising (Fleishman, Drori and Cohen-Or 2003) over the one-ring: moves each
/// vertex along its normal, weighting neighbours by distance and by offset, so edges survive.
io::Mesh denoise(const io::Mesh& mesh, const CleanOptions& o, CleanStep& step) {
    io::Mesh out = mesh;
    std::vector<std::vector<std::uint32_t>> ring(mesh.vertexCount());
    for (const io::Triangle& t : mesh.triangles)
        for (int i = 0; i < 3; ++i) ring[t[i]].push_back(t[(i + 1) % 3]), ring[t[i]].push_back(t[(i + 2) % 3]);
    const double sigmaC = std::max(1e-6, geometry::meanEdgeLength(mesh));
    const double cosFeature = std::cos(o.denoiseFeatureDeg * kPi / 180);
    double moved = 0;
    for (int iteration = 0; iteration < o.denoiseIterations; ++iteration) {
        std::vector<io::Vec3f> normals = geometry::vertexNormals(out), next = out.positions;
        tbb::parallel_for(std::size_t(0), out.vertexCount(), [&](std::size_t v) {
            const io::Vec3f& p = out.positions[v];
            const io::Vec3f& n = normals[v];
            std::vector<double> offsets;
            for (std::uint32_t q : ring[v])
                if (normals[q][0] * n[0] + normals[q][1] * n[1] + normals[q][2] * n[2] >= cosFeature)
                    offsets.push_back(n[0] * (out.positions[q][0] - p[0]) + n[1] * (out.positions[q][1] - p[1]) +
                                      n[2] * (out.positions[q][2] - p[2]));
            if (offsets.size() < 2) return;
            double mean = std::accumulate(offsets.begin(), offsets.end(), 0.0) / offsets.size(), var = 0;
            for (double h : offsets) var += (h - mean) * (h - mean);
            double sigmaS = std::max(1e-6, std::sqrt(var / offsets.size()));
            double sum = 0, weights = 0;
            std::size_t i = 0;
            for (std::uint32_t q : ring[v]) {
                if (normals[q][0] * n[0] + normals[q][1] * n[1] + normals[q][2] * n[2] < cosFeature) continue;
                double t = length(p, out.positions[q]), h = offsets[i++];
                double w = std::exp(-t * t / (2 * sigmaC * sigmaC)) * std::exp(-h * h / (2 * sigmaS * sigmaS));
                sum += w * h, weights += w;
            }
            if (weights > 0)
                for (int k = 0; k < 3; ++k) next[v][k] = float(p[k] + n[k] * sum / weights);
        });
        for (std::size_t v = 0; v < next.size(); ++v) moved = std::max(moved, length(next[v], out.positions[v]));
        out.positions.swap(next);
    }
    step.note =
        std::to_string(o.denoiseIterations) + " bilateral iterations, largest move " + std::to_string(moved) + " m";
    return out;
}

io::Mesh dropIsolatedVertices(const io::Mesh& mesh, CleanStep& step) {
    std::vector<bool> used(mesh.vertexCount(), false);
    for (const io::Triangle& t : mesh.triangles)
        for (std::uint32_t v : t) used[v] = true;
    for (std::size_t v = 0; v < used.size(); ++v) used[v] = !used[v];
    step.note = "vertices used by no triangle";
    return removeVertices(mesh, used, step);
}

void orient(io::Mesh& mesh, CleanStep& step) {
    const OrientationReport r = orientOutward(mesh);
    step.note = fmt::format(
        "{} triangles re-wound to agree with their neighbours; {} of {} pieces turned outward ({} triangles)",
        r.rewoundTriangles, r.flippedPieces, r.pieces, r.flippedTriangles);
    if (r.undecidedPieces) step.note += fmt::format("; {} pieces without a vote kept as they were", r.undecidedPieces);
}

CleanStep namedStep(const char* name) {
    CleanStep s;
    s.step = name;
    return s;
}

void checkInput(const io::Mesh& scan, const CleanOptions& o) {
    if (scan.positions.empty()) throw CleanError("the scan is empty (no vertices)");
    if (!o.expectBody) return;
    try {
        io::checkBodyExtent(scan, io::LengthUnit::Metre, "scan");
    } catch (const io::MeshIoError& e) {
        throw CleanError(std::string(e.what()) + " (set expect_body: false for a non-body object)");
    }
}

} // namespace

CleanResult cleanScan(const io::Mesh& scan, const CleanOptions& o,
                      const std::function<void(double, const std::string&)>& progress) {
    checkInput(scan, o);
    auto report = [&](double f, const char* what) {
        if (progress) progress(f, what);
    };
    CleanResult result;
    auto step = [&](const char* name) -> CleanStep& {
        result.steps.push_back(namedStep(name));
        return result.steps.back();
    };
    const bool isMesh = !scan.triangles.empty();
    io::Mesh mesh = scan;
    report(0.0, "weld");
    if (isMesh) {
        mesh = weldVertices(mesh, o.weldTolerance, step("duplicate vertices"));
        mesh = removeDegenerate(mesh, o, step("degenerate and needle triangles"));
        mesh = removeDuplicateTriangles(mesh, step("duplicate triangles"));
        mesh = removeNonManifoldEdges(mesh, step("non-manifold edges"));
        // Before the floor: an export's patch may hold floor and feet wound inward together.
        report(0.1, "orientation"); // the ray votes: half the time on a virtual scan
        if (o.orient) orient(mesh, step("orientation"));
    }
    result.spacing = medianSpacing(mesh);
    const double outlierRadius =
        o.outlierRadius > 0 ? o.outlierRadius : std::max(o.minOutlierRadius, o.radiusSpacings * result.spacing);
    double total = 0; // what the guarded steps may take a share of: area, or points of a cloud
    for (const io::Triangle& t : mesh.triangles) total += triangleArea(mesh, t);
    if (!isMesh) total = double(mesh.vertexCount());
    report(0.6, "floor");
    // Each removal may take everything (a flat object is all floor): say which one did, before
    // a later step meets an empty mesh.
    auto requireLeft = [&](const char* after, const char* hint) {
        if (mesh.positions.empty() || (isMesh && mesh.triangles.empty()))
            throw CleanError("nothing is left of the scan's " + std::to_string(scan.vertexCount()) +
                             " vertices after removing " + after + " (" + hint + ")");
    };
    if (isMesh) requireLeft("degenerate triangles", "every triangle is degenerate or a needle: check needle_ratio");
    if (o.removeFloor) {
        mesh = removeFloor(mesh, o, step("floor"), result);
        requireLeft("the floor",
                    "all of it lies in its lowest plane: a flat object, or the wrong up axis? floor: false keeps it");
    }
    report(0.65, "outliers");
    std::size_t si = result.steps.size();
    result.steps.push_back(namedStep("statistical outliers"));
    result.steps.push_back(namedStep("radius outliers"));
    mesh = removeOutliers(mesh, o, outlierRadius, result.steps[si], result.steps[si + 1], total, result.warnings);
    requireLeft("outliers", "check the units and outlier_radius");
    report(0.77, "components");
    if (isMesh) {
        std::size_t li = result.steps.size();
        result.steps.push_back(namedStep("doubled layers"));
        result.steps.push_back(namedStep("small components"));
        mesh = removeLayersAndFragments(mesh, o, result.steps[li], result.steps[li + 1], total, result.warnings);
        mesh = dropIsolatedVertices(mesh, step("isolated vertices"));
        mesh = splitNonManifoldVertices(mesh, step("non-manifold vertices"));
        if (o.denoiseIterations > 0) mesh = denoise(mesh, o, step("denoising"));
    }
    report(1.0, "done");
    requireLeft("layers and fragments", "check layer_distance and min_component_fraction");
    result.mesh = std::move(mesh);
    return result;
}

} // namespace soma::clean
