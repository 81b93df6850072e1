#include "nodes/remesh/remesh_common.h"

#include "geometry/mesh_topology.h"
#include "geometry/mesh_geometry.h"
#include "geometry/point_index.h"
#include "geometry/surface_distance.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace soma::remesh {

namespace {

void bounds(const std::vector<io::Vec3f>& points, io::Vec3f& lo, io::Vec3f& hi) {
    lo = hi = points.front();
    for (const io::Vec3f& p : points)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
}

double signedVolume(const io::Mesh& m) {
    double v = 0;
    for (const io::Triangle& t : m.triangles) {
        const io::Vec3f &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
        v += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
              double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
              double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) /
             6.0;
    }
    return v;
}

void checkClosedManifold(const io::Mesh& mesh) {
    geometry::OpenEdges open = geometry::countOpenEdges(geometry::countEdgeUses(mesh.triangles));
    if (open.boundary || open.nonManifold)
        throw RemeshError(fmt::format("the surface is not closed and manifold ({} boundary, {} non-manifold edges)",
                                      open.boundary, open.nonManifold));
}

double edge(const io::Vec3f& a, const io::Vec3f& b) {
    return std::sqrt(double(a[0] - b[0]) * (a[0] - b[0]) + double(a[1] - b[1]) * (a[1] - b[1]) +
                     double(a[2] - b[2]) * (a[2] - b[2]));
}

std::vector<io::Vec3f> subsample(const std::vector<io::Vec3f>& v, std::size_t n) {
    std::vector<io::Vec3f> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(v[i * v.size() / n]);
    return out;
}

/// Points on a grid of `spacing` inside every triangle longer than two spacings, with the
/// triangle's normal: a coarse mesh (SHREC's and SCAPE's 1.5-2 cm edges) gives Poisson too few
/// points to keep apart surfaces closer than its edges (the thighs), and it webs them together.
std::size_t sampleLargeTriangles(const io::Mesh& scan, double spacing, OrientedPoints& out) {
    if (!(spacing > 0)) return 0;
    const std::size_t before = out.points.size();
    for (const io::Triangle& t : scan.triangles) {
        const io::Vec3f &a = scan.positions[t[0]], &b = scan.positions[t[1]], &c = scan.positions[t[2]];
        const double longest = std::max({edge(a, b), edge(b, c), edge(c, a)});
        if (longest <= 2 * spacing) continue;
        const io::Vec3f n = geometry::triangleNormal(scan, t);
        if (n[0] == 0 && n[1] == 0 && n[2] == 0) continue;
        const int steps = int(std::ceil(longest / spacing));
        for (int i = 0; i <= steps; ++i)
            for (int j = 0; i + j <= steps; ++j) {
                if ((i == 0 && j == 0) || i == steps || j == steps) continue; // the corners are the scan's vertices
                const float u = float(i) / steps, w = float(j) / steps;
                out.points.push_back({a[0] + u * (b[0] - a[0]) + w * (c[0] - a[0]),
                                      a[1] + u * (b[1] - a[1]) + w * (c[1] - a[1]),
                                      a[2] + u * (b[2] - a[2]) + w * (c[2] - a[2])});
                out.normals.push_back(n);
            }
    }
    return out.points.size() - before;
}

} // namespace

OrientedPoints thinCloserThan(const OrientedPoints& input, double distance) {
    const std::size_t n = input.points.size();
    if (!(distance > 0) || n < 2) return input;
    // Neighbours within `distance` of every point, on all threads; then one greedy pass in scan
    // order (a kept point drops its near neighbours), so the result does not depend on threads.
    constexpr std::size_t kNeighbours = 12;
    geometry::PointIndex index(input.points);
    const float limit = float(distance * distance);
    std::vector<std::array<std::uint32_t, kNeighbours>> near(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2048), [&](const tbb::blocked_range<std::size_t>& r) {
        std::array<std::uint32_t, kNeighbours + 1> ids;
        std::array<float, kNeighbours + 1> d2;
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            std::size_t found = index.nearest(input.points[i], kNeighbours + 1, ids.data(), d2.data()), m = 0;
            near[i].fill(UINT32_MAX);
            for (std::size_t j = 0; j < found; ++j)
                if (ids[j] != i && d2[j] <= limit) near[i][m++] = ids[j];
        }
    });
    std::vector<char> dropped(n, 0);
    OrientedPoints out;
    for (std::size_t i = 0; i < n; ++i) {
        if (dropped[i]) continue;
        out.points.push_back(input.points[i]), out.normals.push_back(input.normals[i]);
        for (std::uint32_t j : near[i])
            if (j != UINT32_MAX) dropped[j] = 1;
    }
    return out;
}

OrientedPoints orientedScanPoints(const io::Mesh& scan, NormalSource source, int neighbours,
                                  std::vector<std::string>& notes, double sampleSpacing) {
    OrientedPoints out;
    if (source != NormalSource::Estimate && scan.normals.size() == scan.positions.size() && !scan.normals.empty()) {
        out.points = scan.positions, out.normals = scan.normals;
        notes.push_back("normals: from the scan");
        return out;
    }
    if (source != NormalSource::Estimate && !scan.triangles.empty()) {
        std::vector<io::Vec3f> normals = geometry::vertexNormals(scan);
        for (std::size_t v = 0; v < normals.size(); ++v)
            if (normals[v][0] != 0 || normals[v][1] != 0 || normals[v][2] != 0)
                out.points.push_back(scan.positions[v]), out.normals.push_back(normals[v]);
        const std::size_t samples = sampleLargeTriangles(scan, sampleSpacing, out);
        notes.push_back(
            samples
                ? fmt::format("normals: from the scan's triangle winding; {} points sampled inside triangles longer "
                              "than {:g} m",
                              samples, 2 * sampleSpacing)
                : std::string("normals: from the scan's triangle winding"));
        return out;
    }
    if (source == NormalSource::Scan)
        throw RemeshError("normals: scan requested, but the scan has neither normals nor triangles");
    std::size_t dropped = 0;
    out = estimateNormals(scan.positions, neighbours, &dropped);
    notes.push_back(fmt::format(
        "normals: estimated (jet fitting, MST orientation over {} neighbours; {} points unoriented and dropped)",
        neighbours, dropped));
    return out;
}

RemeshResult finishSurface(io::Mesh surface, const io::Mesh& scan, const FinishOptions& o, double voxel) {
    RemeshResult result;
    // Both failures below mean the same: the oriented points do not bound a volume.
    const char* why = "the scan's points do not enclose a volume (an open sheet left in it, such as a floor or a wall, "
                      "or normals that point inward?)";
    if (surface.triangles.empty()) throw RemeshError(fmt::format("the reconstruction produced no surface: {}", why));
    if (signedVolume(surface) < 0)
        for (io::Triangle& t : surface.triangles) std::swap(t[1], t[2]);
    if (o.isotropicEdge > 0) surface = isotropicRemesh(surface, o.isotropicEdge, o.isotropicIterations);
    geometry::SurfaceDistance support(scan, 10);
    std::vector<double> distance = support.distances(surface.positions);
    // Trimming: closed pieces that no scan point supports are artefacts of the solve, and so are
    // pieces under two voxels across (8-vertex blobs of 1 mm beside the face and the feet of a
    // synthetic MakeHuman scan): the contouring cannot resolve a shape that small. Drop both.
    std::uint32_t count = 0;
    std::vector<std::uint32_t> component = geometry::vertexComponents(surface, &count);
    std::vector<bool> supported(count, false);
    for (std::size_t v = 0; v < distance.size(); ++v)
        supported[component[v]] = supported[component[v]] || distance[v] <= o.fidelity.supportDistance;
    const std::vector<bool> resolved = piecesAtLeast(surface, component, count, 2 * voxel, o.resolvedAxes);
    std::vector<bool> keep(surface.vertexCount());
    for (std::size_t v = 0; v < keep.size(); ++v) keep[v] = supported[component[v]] && resolved[component[v]];
    result.droppedComponents = std::size_t(std::count(supported.begin(), supported.end(), false));
    std::size_t tinyPieces = 0;
    for (std::uint32_t c = 0; c < count; ++c) tinyPieces += supported[c] && !resolved[c];
    std::vector<float>& measured = surface.scalars[kMeasuredScalar];
    measured.resize(surface.vertexCount());
    for (std::size_t v = 0; v < distance.size(); ++v)
        measured[v] = distance[v] <= o.fidelity.supportDistance ? 1.0f : 0.0f;
    surface = geometry::compactMesh(surface, keep, std::vector<bool>(surface.triangleCount(), true), true);
    if (surface.triangles.empty())
        throw RemeshError(fmt::format("no closed part of the reconstructed surface lies within {} m of the scan: {}",
                                      o.fidelity.supportDistance, why));
    checkClosedManifold(surface);
    if (o.checkSelfIntersections && selfIntersects(surface))
        throw RemeshError("the reconstructed surface intersects itself");
    std::vector<double> kept;
    for (std::size_t v = 0; v < keep.size(); ++v)
        if (keep[v]) kept.push_back(distance[v]);
    result.quality = assessFidelity(surface, kept, scan, o.fidelity);
    result.quality.piecesRemoved = result.droppedComponents + tinyPieces;
    const std::vector<float>& flags = surface.scalars[kMeasuredScalar];
    result.measuredFraction = double(std::count(flags.begin(), flags.end(), 1.0f)) / double(flags.size());
    if (result.droppedComponents)
        result.warnings.push_back(fmt::format("{} unsupported closed pieces trimmed", result.droppedComponents));
    if (tinyPieces)
        result.notes.push_back(fmt::format("{} closed pieces under {:.0f} mm across trimmed", tinyPieces, 2e3 * voxel));
    result.droppedComponents += tinyPieces;
    result.mesh = std::move(surface);
    return result;
}

RemeshResult remeshPoisson(const io::Mesh& scan, const PoissonRemeshOptions& o, const Progress& progress) {
    if (scan.positions.empty()) throw RemeshError("the scan is empty");
    auto report = [&](double f, const char* what) {
        if (progress) progress(f, what);
    };
    std::vector<std::string> notes;
    report(0.0, "normals");
    OrientedPoints input = orientedScanPoints(scan, o.normals, o.normalNeighbours, notes, o.contour.voxel);
    if (o.minPointDistance > 0) {
        std::size_t before = input.points.size();
        input = thinCloserThan(input, o.minPointDistance);
        notes.push_back(fmt::format("{} points thinned to {} at least {} m apart", before, input.points.size(),
                                    o.minPointDistance));
    }
    if (o.pointSpacing > 0) {
        std::size_t before = input.points.size();
        input = thinOnGrid(input, o.pointSpacing);
        notes.push_back(
            fmt::format("{} points thinned to {} on a {} m grid", before, input.points.size(), o.pointSpacing));
    }
    if (input.points.size() > o.maxPoints) {
        notes.push_back(fmt::format("{} points subsampled evenly to {}", input.points.size(), o.maxPoints));
        input.points = subsample(input.points, o.maxPoints), input.normals = subsample(input.normals, o.maxPoints);
    }
    io::Vec3f lo, hi;
    bounds(input.points, lo, hi);
    // The coarse lattice must fit before the solve is paid for.
    double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) + 0.0;
    double coarse = o.contour.voxel * o.contour.coarseFactor;
    double cells = std::pow(extent / coarse + 5, 3);
    if (cells > double(o.contour.maxSamples))
        throw RemeshError(
            fmt::format("a {:.3g} m scan would need about {:.3g} coarse samples at {} m, over the bound of {}: "
                        "wrong units, or a larger voxel",
                        extent, cells, coarse, double(o.contour.maxSamples)));
    report(0.03, "Poisson solve");
    PoissonFunction function(input, o.solver);
    notes.push_back(fmt::format("Poisson: {} points, {} Delaunay vertices, {} solver iterations", input.points.size(),
                                function.delaunayVertices(), function.solverIterations()));
    bool bounded = function.solverIterations() >= std::size_t(o.solver.maxSolverIterations);
    report(0.7, "contouring");
    // Margin: a hole fill may bulge past the scan's box (top of the head, soles).
    double margin = 0.05 * extent;
    for (int k = 0; k < 3; ++k) lo[k] -= float(margin), hi[k] += float(margin);
    ImplicitFunction f = [&](const std::vector<io::Vec3f>& p, std::vector<float>& v) { function.evaluate(p, v); };
    io::Mesh surface = contourImplicit(f, lo, hi, o.contour);
    FinishOptions finish = o.finish;
    // A surface moveOntoZero checked needs no second self-intersection test unless remeshed again.
    if (moveOntoZero(f, surface, o.contour.voxel, o.contour.zeroSteps) && finish.isotropicEdge <= 0)
        finish.checkSelfIntersections = false;
    report(0.85, "finishing");
    RemeshResult result = finishSurface(std::move(surface), scan, finish, o.contour.voxel);
    result.notes.insert(result.notes.begin(), notes.begin(), notes.end());
    if (bounded) result.warnings.push_back("the Poisson solver stopped at its iteration bound (max_solver_iterations)");
    report(1.0, "done");
    return result;
}

RemeshResult remeshVdb(const io::Mesh& scan, const VdbRemeshOptions& o, const Progress& progress) {
    SealingReport sealing{o.closing.seamSize, true};
    io::Mesh surface = closeByLevelSet(
        scan, o.closing,
        [&](double f, const std::string& what) {
        if (progress) progress(0.8 * f, what);
        },
        &sealing);
    if (progress) progress(0.8, "finishing");
    FinishOptions finish = o.finish;
    finish.resolvedAxes = 2; // as closeByLevelSet counted the pieces
    RemeshResult result = finishSurface(std::move(surface), scan, finish, o.closing.voxel);
    if (!sealing.followsSkin)
        result.warnings.push_back(fmt::format(
            "plugs under the skin continued across their holes leaked at seam_size = {} m: sealed with the closing's "
            "whole solid near the rims (it may bridge a gap beside a hole) at a {:.3g} m seam",
            o.closing.seamSize, sealing.seam));
    else if (sealing.seam > o.closing.seamSize)
        result.warnings.push_back(fmt::format("the seal leaked at seam_size = {} m and held at a {:.3g} m seam: gaps "
                                              "narrower than that (an arm close to the trunk) are webbed",
                                              o.closing.seamSize, sealing.seam));
    if (sealing.skinP95 > o.closing.voxel / 2)
        result.warnings.push_back(fmt::format(
            "every seal up to hole_size = {} m left the skin behind (5% of the scan over {:.1f} mm from the best, at a "
            "{:.3g} m seam): the closing leaked into the body; remesh.poisson may follow this scan",
            o.closing.holeSize, 1e3 * sealing.skinP95, sealing.seam));
    if (progress) progress(1.0, "done");
    return result;
}

} // namespace soma::remesh
