#include "hw/phantoms.h"
#include "geometry/constants.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

namespace soma::hw {

namespace {

using io::Mesh;
using io::Triangle;
using io::Vec3f;
using soma::geometry::kPi;

void require(bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(what);
}

Vec3f normalised(double x, double y, double z) {
    double n = std::sqrt(x * x + y * y + z * z);
    return {static_cast<float>(x / n), static_cast<float>(y / n), static_cast<float>(z / n)};
}

Mesh unitIcosphere(int subdivisions) {
    require(subdivisions >= 0 && subdivisions <= 8, "sphere subdivisions must be in [0, 8]");
    const double t = (1 + std::sqrt(5.0)) / 2;
    Mesh mesh;
    for (auto [x, y, z] : {std::array<double, 3>{-1, t, 0},
                           {1, t, 0},
                           {-1, -t, 0},
                           {1, -t, 0},
                           {0, -1, t},
                           {0, 1, t},
                           {0, -1, -t},
                           {0, 1, -t},
                           {t, 0, -1},
                           {t, 0, 1},
                           {-t, 0, -1},
                           {-t, 0, 1}})
        mesh.positions.push_back(normalised(x, y, z));
    mesh.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int level = 0; level < subdivisions; ++level) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            auto key = std::minmax(a, b);
            auto [it, inserted] = midpoints.try_emplace({key.first, key.second}, 0);
            if (inserted) {
                const Vec3f &p = mesh.positions[a], &q = mesh.positions[b];
                mesh.positions.push_back(normalised(double(p[0]) + q[0], double(p[1]) + q[1], double(p[2]) + q[2]));
                it->second = static_cast<std::uint32_t>(mesh.positions.size() - 1);
            }
            return it->second;
        };
        std::vector<Triangle> finer;
        for (const Triangle& f : mesh.triangles) {
            std::uint32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
            for (Triangle child :
                 {Triangle{f[0], ab, ca}, Triangle{f[1], bc, ab}, Triangle{f[2], ca, bc}, Triangle{ab, bc, ca}})
                finer.push_back(child);
        }
        mesh.triangles = std::move(finer);
    }
    mesh.normals = mesh.positions;
    return mesh;
}

/// A closed surface of revolution around z from a profile (r(t), z(t)), t in [0, 1], whose
/// ends lie on the axis (r = 0) or are closed by flat caps.
template <typename Profile>
Mesh revolve(Profile profile, int rings, int segments) {
    Mesh mesh;
    std::uint32_t bottom = 0;
    mesh.positions.push_back({0, 0, static_cast<float>(profile(0.0)[1])});
    for (int i = 1; i < rings; ++i) {
        auto [r, z] = profile(double(i) / rings);
        for (int j = 0; j < segments; ++j) {
            double phi = 2 * kPi * j / segments;
            mesh.positions.push_back(
                {static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)), static_cast<float>(z)});
        }
    }
    auto top = static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.push_back({0, 0, static_cast<float>(profile(1.0)[1])});
    auto at = [&](int ring, int j) { return static_cast<std::uint32_t>(1 + (ring - 1) * segments + (j % segments)); };
    for (int j = 0; j < segments; ++j) {
        mesh.triangles.push_back({bottom, at(1, j + 1), at(1, j)});
        mesh.triangles.push_back({top, at(rings - 1, j), at(rings - 1, j + 1)});
        for (int i = 1; i + 1 < rings; ++i) {
            mesh.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
            mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
        }
    }
    return mesh;
}

} // namespace

Mesh sphere(double radius, int subdivisions) { return ellipsoid(radius, radius, radius, subdivisions); }

Mesh ellipsoid(double a, double b, double c, int subdivisions) {
    require(a > 0 && b > 0 && c > 0, "ellipsoid semi-axes must be positive");
    Mesh mesh = unitIcosphere(subdivisions);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        Vec3f& p = mesh.positions[i];
        p = {static_cast<float>(p[0] * a), static_cast<float>(p[1] * b), static_cast<float>(p[2] * c)};
        mesh.normals[i] = normalised(p[0] / (a * a), p[1] / (b * b), p[2] / (c * c));
    }
    return mesh;
}

Mesh cylinder(double radius, double height, int segments) {
    require(radius > 0 && height > 0 && segments >= 8, "cylinder needs radius, height > 0 and segments >= 8");
    // Rings: the cap centre, the cap rim, then evenly spaced rings along the side.
    int side = std::max(1, static_cast<int>(std::round(height / (2 * kPi * radius / segments))));
    int rings = side + 2;
    return revolve(
        [&](double t) {
        int i = static_cast<int>(std::round(t * rings));
        if (i == 0) return std::array<double, 2>{0, -height / 2};
        if (i == rings) return std::array<double, 2>{0, height / 2};
        return std::array<double, 2>{radius, -height / 2 + height * (i - 1) / side};
        },
        rings, segments);
}

Mesh capsule(double radius, double length, int segments) {
    require(radius > 0 && length >= 0 && segments >= 8, "capsule needs radius > 0, length >= 0, segments >= 8");
    int cap = segments / 4, side = std::max(1, static_cast<int>(std::round(length / (2 * kPi * radius / segments))));
    int rings = 2 * cap + side;
    return revolve(
        [&](double t) {
        int i = static_cast<int>(std::round(t * rings));
        if (i <= cap) {
            double theta = kPi / 2 * (1 - double(i) / cap); // polar angle below the equator
            return std::array<double, 2>{radius * std::cos(theta), -length / 2 - radius * std::sin(theta)};
        }
        if (i >= cap + side) {
            double theta = kPi / 2 * double(i - cap - side) / cap;
            return std::array<double, 2>{radius * std::cos(theta), length / 2 + radius * std::sin(theta)};
        }
        return std::array<double, 2>{radius, -length / 2 + length * (i - cap) / side};
        },
        rings, segments);
}

Mesh torus(double majorRadius, double minorRadius, int segments) {
    require(majorRadius > minorRadius && minorRadius > 0 && segments >= 8,
            "torus needs major radius > minor radius > 0 and segments >= 8");
    int around = segments, tube = std::max(8, static_cast<int>(std::round(segments * minorRadius / majorRadius)));
    Mesh mesh;
    for (int i = 0; i < around; ++i)
        for (int j = 0; j < tube; ++j) {
            double u = 2 * kPi * i / around, v = 2 * kPi * j / tube;
            double r = majorRadius + minorRadius * std::cos(v);
            mesh.positions.push_back({static_cast<float>(r * std::cos(u)), static_cast<float>(r * std::sin(u)),
                                      static_cast<float>(minorRadius * std::sin(v))});
        }
    auto at = [&](int i, int j) { return static_cast<std::uint32_t>((i % around) * tube + (j % tube)); };
    for (int i = 0; i < around; ++i)
        for (int j = 0; j < tube; ++j) {
            mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return mesh;
}

double sphereVolume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }
double torusVolume(double R, double r) { return 2 * kPi * kPi * R * r * r; }
double cylinderVolume(double r, double h) { return kPi * r * r * h; }
double capsuleVolume(double r, double l) { return cylinderVolume(r, l) + sphereVolume(r); }

} // namespace soma::hw
