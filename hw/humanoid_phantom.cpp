#include "hw/humanoid_phantom.h"
#include "geometry/constants.h"
#include "io/body_parts.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soma::hw {

namespace {

using soma::geometry::kPi;
// io/body_parts.h's numbers as the plain ints the label arrays hold.
constexpr std::int32_t kHead = std::int32_t(io::BodyPart::Head), kTrunk = std::int32_t(io::BodyPart::Trunk),
                       kArmLeft = std::int32_t(io::BodyPart::ArmLeft), kArmRight = std::int32_t(io::BodyPart::ArmRight),
                       kLegLeft = std::int32_t(io::BodyPart::LegLeft), kLegRight = std::int32_t(io::BodyPart::LegRight);

struct Ring {
    double cx, cy, z, a, b; ///< centre, height, semi-axes along x and y (m)
};

/// Appends a closed, outward-wound surface through `rings` (ascending z), closed at both ends
/// by fans around the first and last ring centres.
void appendLoft(io::Mesh& mesh, const std::vector<Ring>& rings, int segments, std::int32_t label) {
    auto base = static_cast<std::uint32_t>(mesh.positions.size());
    auto push = [&](double x, double y, double z) {
        mesh.positions.push_back({float(x), float(y), float(z)});
        mesh.labels.push_back(label);
    };
    for (const Ring& r : rings)
        for (int j = 0; j < segments; ++j) {
            double phi = 2 * kPi * j / segments;
            push(r.cx + r.a * std::cos(phi), r.cy + r.b * std::sin(phi), r.z);
        }
    auto at = [&](std::size_t ring, int j) { return base + std::uint32_t(ring * segments + (j % segments)); };
    for (std::size_t i = 0; i + 1 < rings.size(); ++i)
        for (int j = 0; j < segments; ++j) {
            mesh.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
            mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
        }
    auto bottom = static_cast<std::uint32_t>(mesh.positions.size());
    push(rings.front().cx, rings.front().cy, rings.front().z);
    auto top = static_cast<std::uint32_t>(mesh.positions.size());
    push(rings.back().cx, rings.back().cy, rings.back().z);
    std::size_t last = rings.size() - 1;
    for (int j = 0; j < segments; ++j) {
        mesh.triangles.push_back({bottom, at(0, j + 1), at(0, j)});
        mesh.triangles.push_back({top, at(last, j), at(last, j + 1)});
    }
}

std::vector<Ring> cylinderRings(double cx, double cy, double z0, double z1, double a, double b) {
    return {{cx, cy, z0, a, b}, {cx, cy, z1, a, b}};
}

} // namespace

double ellipsePerimeter(double a, double b) {
    double h = (a - b) * (a - b) / ((a + b) * (a + b));
    return kPi * (a + b) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));
}

double HumanoidPhantom::lateralSemiAxisAt(double u) const {
    return spec.lateralSemiAxis + spec.lateralWave * std::cos(2 * kPi * (u - 0.2) / 0.8);
}

double HumanoidPhantom::apSemiAxisAt(double u) const {
    double d = (u - 0.55) / 0.18;
    return spec.apSemiAxis + spec.bellyBulge * std::exp(-d * d);
}

HumanoidPhantom humanoidPhantom(const HumanoidPhantomSpec& spec) {
    if (spec.trunkBottom < 0.3 || spec.trunkLength < 0.2 || spec.lateralSemiAxis <= spec.lateralWave ||
        spec.apSemiAxis <= 0 || spec.segments < 16 || spec.ringSpacing <= 0)
        throw std::invalid_argument("humanoidPhantom: implausible trunk dimensions");
    HumanoidPhantom ph;
    ph.spec = spec;
    const double zb = spec.trunkBottom, L = spec.trunkLength, zt = zb + L;
    const int limbSegments = 96;

    // Trunk: exact ellipses every ringSpacing, so every horizontal section is (to within the
    // chord sag of the polygon) the ellipse a(u), b(u).
    std::vector<Ring> trunk;
    int rings = std::max(2, int(std::lround(L / spec.ringSpacing)) + 1);
    double volume = 0;
    for (int i = 0; i < rings; ++i) {
        double u = double(i) / (rings - 1);
        trunk.push_back({0, 0, zb + u * L, ph.lateralSemiAxisAt(u), ph.apSemiAxisAt(u)});
    }
    for (int i = 0; i < 20000; ++i) { // midpoint rule on the analytic trunk
        double u = (i + 0.5) / 20000;
        volume += kPi * ph.lateralSemiAxisAt(u) * ph.apSemiAxisAt(u) * L / 20000;
    }
    appendLoft(ph.mesh, trunk, spec.segments, kTrunk);

    // Neck and head: one surface of revolution (a neck narrowing upward into a sphere) above
    // the trunk's top, so the narrowest section is where the neck meets the head.
    const double neckBottomR = 0.06, neckR = 0.05, headR = 0.10, neckBottom = zt + 0.004, neckTop = zt + 0.09;
    const double theta0 = -std::acos(neckR / headR), headCentre = neckTop - headR * std::sin(theta0);
    std::vector<Ring> head{{0, 0, neckBottom, neckBottomR, neckBottomR}};
    for (int i = 0; i < 48; ++i) {
        double theta = theta0 + (kPi / 2 - theta0) * i / 48;
        head.push_back({0, 0, headCentre + headR * std::sin(theta), headR * std::cos(theta), headR * std::cos(theta)});
    }
    appendLoft(ph.mesh, head, limbSegments, kHead);
    const double cap = headR + (headCentre - neckTop); // height of the spherical segment above the neck
    volume += kPi * (neckTop - neckBottom) * (neckBottomR * neckBottomR + neckBottomR * neckR + neckR * neckR) / 3 +
              kPi * cap * cap * (3 * headR - cap) / 3;
    ph.stature = headCentre + headR;

    // Arms hang beside the trunk, clear of it by 2 cm; their tops mark the axillae.
    const double armR = 0.04, armX = spec.lateralSemiAxis + spec.lateralWave + 0.02 + armR;
    ph.armTop = zt - 0.08; // an axilla 8 cm below the shoulder line, as on a body
    ph.lateralGap = armX - armR;
    for (int side : {+1, -1})
        appendLoft(ph.mesh, cylinderRings(side * armX, 0, zb - 0.10, ph.armTop, armR, armR), limbSegments,
                   side > 0 ? kArmLeft : kArmRight);
    volume += 2 * kPi * armR * armR * (ph.armTop - zb + 0.10);

    // Legs with feet pointing to -y (anterior).
    const double legR = 0.065, legX = 0.08;
    for (int side : {+1, -1}) {
        std::int32_t label = side > 0 ? kLegLeft : kLegRight;
        appendLoft(ph.mesh, cylinderRings(side * legX, 0, 0.065, zb - 0.01, legR, legR), limbSegments, label);
        appendLoft(ph.mesh, cylinderRings(side * legX, -0.06, 0.0, 0.06, 0.045, 0.12), limbSegments, label);
    }
    volume += 2 * (kPi * legR * legR * (zb - 0.01 - 0.065) + kPi * 0.045 * 0.12 * 0.06);
    ph.bodyVolume = volume;

    if (spec.tiltDeg != 0) { // lean sideways about the crotch point
        double t = spec.tiltDeg * kPi / 180, c = std::cos(t), s = std::sin(t);
        for (io::Vec3f& p : ph.mesh.positions) {
            double x = p[0], z = p[2] - zb;
            p[0] = float(c * x + s * z);
            p[2] = float(zb - s * x + c * z);
        }
    }
    return ph;
}

} // namespace soma::hw
