#include "nodes/remesh/surface_quality.h"
#include "geometry/constants.h"

#include "geometry/mesh_geometry.h"
#include "geometry/surface_distance.h"
#include "nodes/remesh/remesh_common.h"
#include "nodes/values/mesh_stats.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace soma::remesh {

namespace {

double angleAt(const io::Vec3f& a, const io::Vec3f& b, const io::Vec3f& c) {
    double u[3], v[3];
    for (int k = 0; k < 3; ++k) u[k] = double(b[k]) - a[k], v[k] = double(c[k]) - a[k];
    double dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    double nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]),
           nv = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(nu > 0 && nv > 0)) return 0;
    return std::acos(std::clamp(dot / (nu * nv), -1.0, 1.0)) * 180 / geometry::kPi;
}

double radiusRatio(const io::Vec3f& a, const io::Vec3f& b, const io::Vec3f& c) {
    auto len = [](const io::Vec3f& p, const io::Vec3f& q) {
        return std::sqrt(double(p[0] - q[0]) * (p[0] - q[0]) + double(p[1] - q[1]) * (p[1] - q[1]) +
                         double(p[2] - q[2]) * (p[2] - q[2]));
    };
    double x = len(a, b), y = len(b, c), z = len(c, a), s = (x + y + z) / 2;
    double area = std::sqrt(std::max(0.0, s * (s - x) * (s - y) * (s - z)));
    if (!(area > 0)) return 0;
    double rIn = area / s, rCirc = x * y * z / (4 * area);
    return 2 * rIn / rCirc;
}

void triangleQuality(const io::Mesh& m, SurfaceAccuracy& a) {
    std::vector<double> minAngles;
    double ratio = 0;
    for (const io::Triangle& t : m.triangles) {
        const io::Vec3f &p = m.positions[t[0]], &q = m.positions[t[1]], &r = m.positions[t[2]];
        minAngles.push_back(std::min({angleAt(p, q, r), angleAt(q, r, p), angleAt(r, p, q)}));
        ratio += radiusRatio(p, q, r);
    }
    if (minAngles.empty()) return;
    std::sort(minAngles.begin(), minAngles.end());
    a.minAngleDeg = minAngles.front();
    a.angleP5Deg = minAngles[minAngles.size() / 20];
    a.meanRadiusRatio = ratio / double(minAngles.size());
}

} // namespace

SurfaceAccuracy compareToTruth(const io::Mesh& result, const io::Mesh& truth) {
    SurfaceAccuracy a;
    geometry::SurfaceDistance toTruth(truth, 12), toResult(result, 12);
    std::vector<double> d = toTruth.distances(result.positions),
                        area = geometry::vertexAreas(result); // a third of each vertex's triangles
    const std::vector<float>* flag = io::vertexScalar(result, kMeasuredScalar);
    std::vector<double> measured, filled, measuredArea, filledArea;
    for (std::size_t v = 0; v < d.size(); ++v) {
        bool isMeasured = !flag || (*flag)[v] > 0.5f;
        (isMeasured ? measured : filled).push_back(d[v]);
        (isMeasured ? measuredArea : filledArea).push_back(area[v]);
    }
    a.resultToTruth = summarizeDistances(d, area);
    a.measuredToTruth = summarizeDistances(measured, measuredArea);
    a.filledToTruth = summarizeDistances(filled, filledArea);
    // Vertices stand for half of the truth's area, centroids for the other half.
    std::vector<io::Vec3f> samples = truth.positions;
    std::vector<double> sampleArea = geometry::vertexAreas(truth);
    for (double& w : sampleArea) w /= 2;
    for (const io::Triangle& t : truth.triangles) {
        io::Vec3f c{};
        for (int k = 0; k < 3; ++k)
            c[k] = (truth.positions[t[0]][k] + truth.positions[t[1]][k] + truth.positions[t[2]][k]) / 3;
        samples.push_back(c);
        sampleArea.push_back(geometry::triangleArea(truth, t) / 2);
    }
    a.truthToResult = summarizeDistances(toResult.distances(samples), sampleArea);
    nodes::MeshStats rs = nodes::computeMeshStats(result), ts = nodes::computeMeshStats(truth);
    a.volume = rs.volume, a.truthVolume = ts.volume;
    a.volumeErrorPercent = ts.volume != 0 ? 100 * (rs.volume - ts.volume) / ts.volume : 0;
    a.components = rs.components, a.boundaryEdges = rs.boundaryEdges, a.nonManifoldEdges = rs.nonManifoldEdges;
    if (rs.closed() && rs.components == 1) a.genus = (2 - rs.eulerCharacteristic) / 2;
    a.triangles = rs.triangles;
    triangleQuality(result, a);
    return a;
}

std::string describeAccuracy(const SurfaceAccuracy& a) {
    auto line = [](const char* what, const DistanceStats& s) {
        return fmt::format("  {:<18} mean {:.3f} mm, p95 {:.3f} mm, max {:.3f} mm ({} points; by area: mean {:.3f} mm, "
                           "p95 {:.3f} mm)\n",
                           what, 1e3 * s.mean, 1e3 * s.p95, 1e3 * s.max, s.count, 1e3 * s.areaMean, 1e3 * s.areaP95);
    };
    return line("result->truth", a.resultToTruth) + line("  measured", a.measuredToTruth) +
           line("  filled", a.filledToTruth) + line("truth->result", a.truthToResult) +
           fmt::format("  volume {:.6f} m^3 vs {:.6f} m^3 ({:+.3f}%), {} component(s), genus {}, {} boundary / {} "
                       "non-manifold edges\n"
                       "  {} triangles, min angle {:.2f} deg, 5th percentile {:.2f} deg, mean radius ratio {:.3f}\n",
                       a.volume, a.truthVolume, a.volumeErrorPercent, a.components, a.genus, a.boundaryEdges,
                       a.nonManifoldEdges, a.triangles, a.minAngleDeg, a.angleP5Deg, a.meanRadiusRatio);
}

std::string accuracyJson(const SurfaceAccuracy& a) {
    auto stats = [](const char* key, const DistanceStats& s) {
        return fmt::format(
            "\"{0}_mean_mm\": {1:.4f}, \"{0}_p95_mm\": {2:.4f}, \"{0}_max_mm\": {3:.4f}, \"{0}_count\": {4}, "
            "\"{0}_area_mean_mm\": {5:.4f}, \"{0}_area_p95_mm\": {6:.4f}",
            key, 1e3 * s.mean, 1e3 * s.p95, 1e3 * s.max, s.count, 1e3 * s.areaMean, 1e3 * s.areaP95);
    };
    return "{" + stats("result_to_truth", a.resultToTruth) + ", " + stats("measured_to_truth", a.measuredToTruth) +
           ", " + stats("filled_to_truth", a.filledToTruth) + ", " + stats("truth_to_result", a.truthToResult) +
           fmt::format(", \"volume_m3\": {:.8f}, \"truth_volume_m3\": {:.8f}, \"volume_error_percent\": {:.4f}, "
                       "\"components\": {}, "
                       "\"genus\": {}, \"boundary_edges\": {}, \"non_manifold_edges\": {}, \"triangles\": {}, "
                       "\"min_angle_deg\": {:.3f}, "
                       "\"angle_p5_deg\": {:.3f}, \"mean_radius_ratio\": {:.4f}}}",
                       a.volume, a.truthVolume, a.volumeErrorPercent, a.components, a.genus, a.boundaryEdges,
                       a.nonManifoldEdges, a.triangles, a.minAngleDeg, a.angleP5Deg, a.meanRadiusRatio);
}

} // namespace soma::remesh
