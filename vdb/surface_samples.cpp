// Surface samples for the area projection transform: a triangle mesh cut into congruent pieces
// no wider than the spacing, or a point cloud with an area per point.
#include "vdb/area_projection.h"
#include "geometry/constants.h"
#include "geometry/vec3.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace soma::vdb {

using openvdb::Vec3d;
using openvdb::Vec3I;
using openvdb::Vec3s;
using soma::geometry::kPi;

namespace {

/// k for a k x k subdivision whose pieces have edges no longer than `spacing`.
std::size_t subdivisions(double longestEdge, double spacing) {
    return std::max<std::size_t>(1, std::size_t(std::ceil(longestEdge / spacing)));
}

/// Samples for one triangle: k^2 congruent pieces, unless the triangle is a sliver whose k^2
/// would exceed 4 times its area in spacing^2 (then that many quasi-random samples instead).
std::size_t sampleCount(double area, double longestEdge, double spacing) {
    if (!(area > 0.0)) return 0;
    std::size_t k = subdivisions(longestEdge, spacing);
    std::size_t byArea = std::max<std::size_t>(1, std::size_t(std::ceil(area / (spacing * spacing))));
    return k * k <= 4 * byArea ? k * k : byArea;
}

} // namespace

double SurfaceSamples::totalArea() const {
    double sum = 0.0;
    for (float a : areas) sum += a;
    return sum;
}

SurfaceSamples sampleTriangleMesh(const std::vector<Vec3s>& points, const std::vector<Vec3I>& triangles, double spacing,
                                  const std::vector<Vec3s>* vertexNormals) {
    if (!(spacing > 0.0)) throw std::invalid_argument("sampleTriangleMesh: spacing must be positive");
    if (vertexNormals && vertexNormals->size() != points.size())
        throw std::invalid_argument("sampleTriangleMesh: one vertex normal per point expected");
    // Counts first, so the samples can be written in parallel without locks.
    std::vector<std::size_t> first(triangles.size() + 1, 0);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const Vec3I& f = triangles[t];
        for (int i = 0; i < 3; ++i)
            if (f[i] >= points.size()) throw std::invalid_argument("sampleTriangleMesh: triangle index out of range");
        const Vec3d a(points[f[0]]), b(points[f[1]]), c(points[f[2]]);
        double area = 0.5 * (b - a).cross(c - a).length();
        double edge = std::max({(b - a).length(), (c - b).length(), (a - c).length()});
        first[t + 1] = first[t] + sampleCount(area, edge, spacing);
    }
    SurfaceSamples samples;
    samples.positions.resize(first.back());
    samples.normals.resize(first.back());
    samples.areas.resize(first.back());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles.size(), 1024),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t t = r.begin(); t != r.end(); ++t) {
            std::size_t count = first[t + 1] - first[t];
            if (count == 0) continue;
            const Vec3I& f = triangles[t];
            const Vec3d a(points[f[0]]), b(points[f[1]]), c(points[f[2]]);
            Vec3d cross = (b - a).cross(c - a);
            const double area = 0.5 * cross.length();
            const Vec3d faceNormal = cross / cross.length();
            const float piece = static_cast<float>(area / count);
            std::size_t out = first[t];
            auto emit = [&](double u, double v) { // barycentric (1 - u - v, u, v)
                Vec3d p = a + u * (b - a) + v * (c - a);
                Vec3d n = faceNormal;
                if (vertexNormals) {
                    n = (1 - u - v) * Vec3d((*vertexNormals)[f[0]]) + u * Vec3d((*vertexNormals)[f[1]]) +
                        v * Vec3d((*vertexNormals)[f[2]]);
                    double len = n.length();
                    n = len > 0 ? n / len : faceNormal;
                }
                samples.positions[out] = Vec3s(p);
                samples.normals[out] = Vec3s(n);
                samples.areas[out] = piece;
                ++out;
            };
            const double edge = std::max({(b - a).length(), (c - b).length(), (a - c).length()});
            const std::size_t k = subdivisions(edge, spacing);
            if (k * k == count) {
                for (std::size_t i = 0; i < k; ++i)
                    for (std::size_t j = 0; i + j < k; ++j) {
                        emit((i + 1.0 / 3) / k, (j + 1.0 / 3) / k);                    // "upward" sub-triangle
                        if (i + j + 1 < k) emit((i + 2.0 / 3) / k, (j + 2.0 / 3) / k); // "downward" one
                    }
            } else {
                // A sliver: the R2 low-discrepancy sequence folded into the triangle (measure-preserving).
                constexpr double a1 = 0.7548776662466927, a2 = 0.5698402909980532;
                for (std::size_t i = 0; i < count; ++i) {
                    double u = std::fmod(0.5 + a1 * double(i + 1), 1.0), v = std::fmod(0.5 + a2 * double(i + 1), 1.0);
                    if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
                    emit(u, v);
                }
            }
        }
    });
    return samples;
}

SurfaceSamples sampleTriangleMesh(const io::Mesh& mesh, double spacing) {
    std::vector<Vec3s> points;
    points.reserve(mesh.vertexCount());
    for (const io::Vec3f& p : mesh.positions) points.push_back(geometry::toVec3s(p));
    std::vector<Vec3I> triangles;
    triangles.reserve(mesh.triangleCount());
    for (const io::Triangle& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    return sampleTriangleMesh(points, triangles, spacing);
}

SurfaceSamples samplePointCloud(const std::vector<Vec3s>& points, const std::vector<Vec3s>& normals,
                                double areaPerPoint) {
    if (normals.size() != points.size()) throw std::invalid_argument("samplePointCloud: one normal per point expected");
    if (!(areaPerPoint > 0.0)) throw std::invalid_argument("samplePointCloud: area per point must be positive");
    SurfaceSamples samples;
    samples.positions.reserve(points.size());
    samples.normals.reserve(points.size());
    samples.areas.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        double len = normals[i].length();
        if (!(len > 0.0) || !std::isfinite(len)) continue;
        samples.positions.push_back(points[i]);
        samples.normals.push_back(normals[i] / static_cast<float>(len));
        samples.areas.push_back(static_cast<float>(areaPerPoint));
    }
    return samples;
}

double estimateAreaPerPoint(const std::vector<Vec3s>& points, int k) {
    if (k < 2) throw std::invalid_argument("estimateAreaPerPoint: k must be at least 2");
    if (points.size() <= std::size_t(k)) throw std::invalid_argument("estimateAreaPerPoint: too few points");
    const std::size_t probes = std::min<std::size_t>(2000, points.size());
    const std::size_t stride = points.size() / probes;
    std::vector<double> densities(probes);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, probes, 16), [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<float> d2(points.size());
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const Vec3s& p = points[i * stride];
            for (std::size_t j = 0; j < points.size(); ++j) d2[j] = (points[j] - p).lengthSqr();
            // d2 holds the point itself (0): the k-th neighbour is at index k.
            std::nth_element(d2.begin(), d2.begin() + k, d2.end());
            densities[i] = (k - 1) / (kPi * std::max(1e-30, double(d2[std::size_t(k)])));
        }
    });
    std::nth_element(densities.begin(), densities.begin() + densities.size() / 2, densities.end());
    return 1.0 / densities[densities.size() / 2];
}

} // namespace soma::vdb
