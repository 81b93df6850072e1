// fit.body's solver: the built-in body's parameters, posture and placement fitted to a segmented scan
// (the method is in body_fit.h).
#include "nodes/fit/body_fit.h"

#include "geometry/proximity.h"
#include "geometry/surface_distance.h"
#include "hw/subjects/ansur.h"
#include "io/mesh_scalars.h"

#include <Eigen/Cholesky>
#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>

namespace soma::fit {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
double deg(double d) { return d * kPi / 180; }

/// The unknowns, each in units of its finite-difference step (so the normal equations are scaled).
enum Unknown {
    kStature,
    kChest,
    kWaist,
    kHip,
    kShoulder,
    kUpperArm,
    kForearm,
    kCrotch,
    kThigh,
    kCalf,
    kArmGirth,
    kForearmGirth,
    kNeck,
    kAdiposity,
    kAbduction,
    kFlexion,
    kElbow,
    kHipAbduction,
    kTx,
    kTy,
    kTz,
    kYaw,
    kUnknowns
};

/// Step (the unit of the unknown: m, 1 for adiposity, degrees) and bounds, absolute.
struct Range {
    double step, lo, hi;
};

struct Sample {
    Vec3 p; ///< scan frame, m
    hw::BodyPart part;
};

/// What stays fixed during one sex's fit: the start, the ranges, the scan frame.
struct Problem {
    hw::Sex sex;
    std::array<double, kUnknowns> start; ///< natural units (m, degrees, adiposity)
    std::array<Range, kUnknowns> range;
    Eigen::Matrix3d toScanRotation; ///< template axes in scan coordinates (columns)
    Vec3 floorOrigin;               ///< scan frame: on the trunk axis at floor level
    Vec3 pivot;                     ///< template frame: where the template meets floorOrigin at zero translation
};

struct Candidate {
    hw::BodyParameters parameters;
    hw::Pose pose;
    Eigen::Isometry3d toScan;
};

Candidate decode(const Problem& pb, const Eigen::VectorXd& x) {
    auto v = [&](int i) { return std::clamp(pb.start[i] + x[i] * pb.range[i].step, pb.range[i].lo, pb.range[i].hi); };
    hw::BodyParameters b = hw::ansurMeanBody(pb.sex);
    // The template's stature is its neutral posture's: legs apart lower the head by the pelvis drop,
    // so it is fitted, not taken from the scan's standing height.
    b.sex = pb.sex, b.stature = v(kStature);
    b.chestGirth = v(kChest), b.waistGirth = v(kWaist), b.hipGirth = v(kHip), b.shoulderBreadth = v(kShoulder);
    b.upperArmLength = v(kUpperArm), b.forearmLength = v(kForearm), b.crotchHeight = v(kCrotch);
    b.thighGirth = v(kThigh), b.calfGirth = v(kCalf), b.upperArmGirth = v(kArmGirth);
    b.forearmGirth = v(kForearmGirth), b.neckGirth = v(kNeck), b.adiposity = v(kAdiposity);
    hw::Pose q;
    q.name = "fitted";
    q.armClearance = kNaN, q.kneeGap = kNaN;
    q.shoulderAbductionDeg = v(kAbduction), q.shoulderFlexionDeg = v(kFlexion);
    q.elbowFlexionDeg = v(kElbow), q.hipAbductionDeg = v(kHipAbduction);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translate(pb.floorOrigin).rotate(pb.toScanRotation);
    t.translate(Vec3(v(kTx), v(kTy), v(kTz))).rotate(Eigen::AngleAxisd(deg(v(kYaw)), Vec3::UnitZ()));
    t.translate(-pb.pivot);
    return {b, q, t};
}

/// Residuals of one candidate: [skin distances..., part distances...], metres.
Eigen::VectorXd residuals(const Candidate& c, const std::vector<Sample>& samples, double partWeight) {
    const std::size_t n = samples.size();
    Eigen::VectorXd r(2 * n);
    std::optional<hw::BodyShape> shape;
    try {
        shape.emplace(c.parameters, c.pose);
    } catch (const std::invalid_argument&) { // the proportions left the template's range: far from any fit
        r.setConstant(1.0);
        return r;
    }
    const Eigen::Isometry3d toTemplate = c.toScan.inverse();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 q = toTemplate * samples[i].p;
        const openvdb::Vec3d p(q.x(), q.y(), q.z());
        const double d = shape->distance(p);
        r[i] = d;
        // Nearer another part of the template than its own: the part's own primitives pull it.
        r[n + i] = partWeight * (shape->partDistance(p, samples[i].part) - d);
    }
    return r;
}

double huberWeight(double r, double delta) { return std::abs(r) <= delta ? 1.0 : delta / std::abs(r); }
double huberCost(const Eigen::VectorXd& r, double delta) {
    double c = 0;
    for (Eigen::Index i = 0; i < r.size(); ++i) {
        double a = std::abs(r[i]);
        c += a <= delta ? 0.5 * a * a : delta * (a - 0.5 * delta);
    }
    return c;
}

struct Solution {
    Eigen::VectorXd x;
    Eigen::VectorXd r;
    double cost = std::numeric_limits<double>::infinity();
    int iterations = 0;
};

/// Levenberg-Marquardt on the Huber cost (each step re-weights, IRLS), forward differences of one
/// step per unknown, the columns built side by side.
Solution solve(const Problem& pb, const std::vector<Sample>& samples, const BodyFitOptions& o,
               const std::function<void(int)>& tick) {
    Solution s;
    s.x = Eigen::VectorXd::Zero(kUnknowns);
    s.r = residuals(decode(pb, s.x), samples, o.partWeight);
    s.cost = huberCost(s.r, o.huber);
    double lambda = 1e-2;
    for (int it = 0; it < o.iterations; ++it) {
        tick(it);
        Eigen::MatrixXd J(s.r.size(), kUnknowns);
        tbb::parallel_for(0, int(kUnknowns), [&](int k) {
            Eigen::VectorXd x = s.x;
            x[k] += 1;
            J.col(k) = residuals(decode(pb, x), samples, o.partWeight) - s.r;
        });
        Eigen::VectorXd w(s.r.size());
        for (Eigen::Index i = 0; i < s.r.size(); ++i) w[i] = huberWeight(s.r[i], o.huber);
        const Eigen::MatrixXd A = J.transpose() * w.asDiagonal() * J;
        const Eigen::VectorXd g = J.transpose() * w.asDiagonal() * s.r;
        bool improved = false;
        for (int attempt = 0; attempt < 6 && !improved; ++attempt) {
            Eigen::MatrixXd D = A;
            D.diagonal() += lambda * (A.diagonal().array() + 1e-9).matrix();
            Eigen::VectorXd x = s.x - D.ldlt().solve(g);
            for (int k = 0; k < kUnknowns; ++k) // keep x where decode does not clamp, so differences stay live
                x[k] = std::clamp(x[k], (pb.range[k].lo - pb.start[k]) / pb.range[k].step,
                                  (pb.range[k].hi - pb.start[k]) / pb.range[k].step);
            Eigen::VectorXd r = residuals(decode(pb, x), samples, o.partWeight);
            double cost = huberCost(r, o.huber);
            if (cost < s.cost) {
                improved = true;
                const double gain = (s.cost - cost) / s.cost;
                s.x = x, s.r = r, s.cost = cost, lambda = std::max(lambda / 3, 1e-6);
                s.iterations = it + 1;
                if (gain < 1e-6) return s;
            } else
                lambda *= 4;
        }
        if (!improved) return s;
    }
    return s;
}

std::vector<Sample> sampleSkin(const io::Mesh& scan, int count, std::uint64_t seed) {
    const std::vector<float>* measured = io::vertexScalar(scan, io::kMeasuredScalar);
    std::vector<double> cumulative;
    std::vector<std::uint32_t> triangles;
    double total = 0;
    for (std::uint32_t t = 0; t < scan.triangles.size(); ++t) {
        const io::Triangle& tri = scan.triangles[t];
        if (measured && ((*measured)[tri[0]] < 0.5 || (*measured)[tri[1]] < 0.5 || (*measured)[tri[2]] < 0.5)) continue;
        if (scan.labels[tri[0]] == 0) continue;
        total += io::triangleArea(scan, tri);
        cumulative.push_back(total), triangles.push_back(t);
    }
    if (triangles.size() < 100)
        throw std::invalid_argument(fmt::format("fit.body: {} measured skin triangles with a body-part label; at least "
                                                "100 are needed",
                                                triangles.size()));
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> uniform(0, 1);
    std::vector<Sample> samples;
    for (int i = 0; i < count; ++i) {
        const std::size_t k = std::size_t(
            std::lower_bound(cumulative.begin(), cumulative.end(), uniform(random) * total) - cumulative.begin());
        const io::Triangle& tri = scan.triangles[triangles[std::min(k, triangles.size() - 1)]];
        double a = uniform(random), b = uniform(random);
        if (a + b > 1) a = 1 - a, b = 1 - b;
        auto P = [&](int j) {
            return Vec3(scan.positions[tri[j]][0], scan.positions[tri[j]][1], scan.positions[tri[j]][2]);
        };
        samples.push_back({P(0) + a * (P(1) - P(0)) + b * (P(2) - P(0)), hw::BodyPart(scan.labels[tri[0]])});
    }
    return samples;
}

/// A start nearer the scan than the population means, from segment.body's landmarks where given:
/// the crotch height, and the arms scaled so that the template's fingertips reach as far from its
/// acromia as the scan's hands from its shoulders, abducted as the scan's shoulder-hand line is
/// (a start far off lets the solver settle with a hand fitted into the thigh).
void startFromScanLandmarks(Problem& pb, const ScanLandmarks& automatic) {
    auto at = [&](const char* name) -> std::optional<Vec3> {
        auto it = automatic.find(name);
        if (it == automatic.end()) return std::nullopt;
        return Vec3(pb.toScanRotation.transpose() * (it->second - pb.floorOrigin)); // template axes, floor 0
    };
    auto set = [&](int k, double v) { pb.start[k] = std::clamp(v, pb.range[k].lo, pb.range[k].hi); };
    if (std::optional<Vec3> crotch = at("crotch")) set(kCrotch, crotch->z());
    const Candidate c = decode(pb, Eigen::VectorXd::Zero(kUnknowns));
    std::map<std::string, Vec3> t;
    for (const hw::Landmark& l : hw::BodyShape(c.parameters, c.pose).landmarks())
        t[l.name] = Vec3(l.position[0], l.position[1], l.position[2]);
    double scanReach = 0, templateReach = 0, abduction = 0;
    int sides = 0;
    for (const char* side : {"_l", "_r"}) {
        std::optional<Vec3> shoulder = at((std::string("shoulder") + side).c_str()),
                            hand = at((std::string("hand") + side).c_str());
        auto acromion = t.find(std::string("acromion") + side), tip = t.find(std::string("dactylion") + side);
        if (!shoulder || !hand || acromion == t.end() || tip == t.end()) continue;
        const Vec3 d = *hand - *shoulder;
        scanReach += d.norm(), templateReach += (tip->second - acromion->second).norm();
        abduction += std::atan2(std::abs(d.x()), -d.z()) * 180 / kPi, ++sides;
    }
    if (sides == 0 || templateReach <= 0) return;
    const double k = std::clamp(scanReach / templateReach, 0.8, 1.25);
    const double upper = pb.start[kUpperArm] * k, fore = pb.start[kForearm] * k;
    pb.range[kUpperArm] = Range{0.003, 0.75 * upper, 1.3 * upper},
    pb.range[kForearm] = Range{0.003, 0.75 * fore, 1.3 * fore};
    set(kUpperArm, upper), set(kForearm, fore), set(kAbduction, abduction / sides);
}

Problem problemFor(hw::Sex sex, const segment::TrunkFrame& f, const ScanLandmarks& automatic, const io::Mesh& scan) {
    Problem pb;
    pb.sex = sex;
    // The template stands upright on a level floor: its up is the scan's z (segment.body's input is z
    // up), not the trunk axis, which leans a few degrees on a standing body (2.7 on the built-in one).
    const Vec3 z = Vec3::UnitZ();
    const Vec3 y = (f.anterior - z * z.dot(f.anterior)).normalized();
    const Vec3 x = y.cross(z); // the subject's right: the template faces +y with its left at -x
    pb.toScanRotation.col(0) = x, pb.toScanRotation.col(1) = y, pb.toScanRotation.col(2) = z;
    double top = -std::numeric_limits<double>::infinity();
    for (const io::Vec3f& p : scan.positions) top = std::max(top, z.dot(Vec3(p[0], p[1], p[2])));
    pb.floorOrigin = f.origin + z * (top - f.stature - z.dot(f.origin));
    // ANSUR II means, lengths and girths scaled by the stature, as the template's proportions are.
    const hw::BodyParameters m = hw::ansurMeanBody(sex);
    const double s = f.stature / m.stature;
    pb.start = {f.stature,
                m.chestGirth * s,
                m.waistGirth * s,
                m.hipGirth * s,
                m.shoulderBreadth * s,
                m.upperArmLength * s,
                m.forearmLength * s,
                m.crotchHeight * s,
                m.thighGirth * s,
                m.calfGirth * s,
                m.upperArmGirth * s,
                m.forearmGirth * s,
                m.neckGirth * s,
                m.adiposity,
                20,
                0,
                5,
                4,
                0,
                0,
                0,
                0};
    auto girth = [&](double v) { return Range{0.005, 0.55 * v, 1.9 * v}; };
    auto length = [&](double v) { return Range{0.003, 0.75 * v, 1.3 * v}; };
    pb.range = {Range{0.002, 0.98 * f.stature, 1.05 * f.stature},
                girth(pb.start[kChest]),
                girth(pb.start[kWaist]),
                girth(pb.start[kHip]),
                length(pb.start[kShoulder]),
                length(pb.start[kUpperArm]),
                length(pb.start[kForearm]),
                Range{0.003, 0.37 * f.stature, 0.53 * f.stature},
                girth(pb.start[kThigh]),
                girth(pb.start[kCalf]),
                girth(pb.start[kArmGirth]),
                girth(pb.start[kForearmGirth]),
                girth(pb.start[kNeck]),
                Range{0.05, 0, 1},
                Range{1, -5, 100},
                Range{1, -30, 60},
                Range{2, 0, 100},
                Range{1, -5, 25},
                Range{0.002, -0.15, 0.15},
                Range{0.002, -0.15, 0.15},
                Range{0.002, -0.05, 0.05},
                Range{1, -30, 30}};
    startFromScanLandmarks(pb, automatic);
    // The template's trunk axis at the crotch: its crotch landmark's y, so a zero translation puts
    // the template's axis on the scan's.
    pb.pivot = Vec3::Zero();
    const Candidate c = decode(pb, Eigen::VectorXd::Zero(kUnknowns));
    for (const hw::Landmark& l : hw::BodyShape(c.parameters, c.pose).landmarks())
        if (l.name == "crotch") pb.pivot = Vec3(0, l.position[1], 0);
    return pb;
}

const char* regionName(hw::BodyPart p) {
    switch (p) {
    case hw::BodyPart::Head: return "head";
    case hw::BodyPart::Trunk: return "trunk";
    case hw::BodyPart::ArmLeft: return "arm_left";
    case hw::BodyPart::ArmRight: return "arm_right";
    case hw::BodyPart::LegLeft: return "leg_left";
    case hw::BodyPart::LegRight: return "leg_right";
    default: return "unlabelled";
    }
}

RegionResidual regionResidual(const std::string& name, std::vector<double> a) {
    RegionResidual r{name, a.size(), 0, 0, 0};
    if (a.empty()) return r;
    std::sort(a.begin(), a.end());
    for (double v : a) r.mean += v / a.size();
    r.p95 = a[std::min(a.size() - 1, std::size_t(0.95 * (a.size() - 1) + 0.5))];
    r.max = a.back();
    return r;
}

} // namespace

BodyFit fitBody(const io::Mesh& scan, const segment::TrunkFrame& frame, const ScanLandmarks& automatic,
                const BodyFitOptions& o) {
    const auto began = std::chrono::steady_clock::now();
    if (scan.triangles.empty()) throw std::invalid_argument("fit.body: the mesh has no triangles");
    if (scan.labels.size() != scan.vertexCount())
        throw std::invalid_argument(fmt::format("fit.body: the mesh has {} labels for {} vertices; expected "
                                                "segment.body's labelled mesh",
                                                scan.labels.size(), scan.vertexCount()));
    if (!(frame.stature >= 0.8 && frame.stature <= 2.4))
        throw std::invalid_argument(
            fmt::format("fit.body: stature {:.3f} m is outside the template's 0.8-2.4 m", frame.stature));
    const std::vector<Sample> samples = sampleSkin(scan, o.samples, o.seed);

    const Problem problems[2] = {problemFor(hw::Sex::Female, frame, automatic, scan),
                                 problemFor(hw::Sex::Male, frame, automatic, scan)};
    Solution solutions[2];
    int ticks[2] = {0, 0};
    auto tick = [&](int sex, int it) {
        ticks[sex] = it;
        if (o.progress) o.progress(double(ticks[0] + ticks[1]) / (2 * o.iterations), "fitting the body template");
    };
    tbb::parallel_invoke([&] { solutions[0] = solve(problems[0], samples, o, [&](int i) { tick(0, i); }); },
                         [&] { solutions[1] = solve(problems[1], samples, o, [&](int i) { tick(1, i); }); });
    const int kept = solutions[1].cost < solutions[0].cost ? 1 : 0;
    const Solution& s = solutions[kept];
    const Candidate c = decode(problems[kept], s.x);

    BodyFit fit;
    fit.parameters = c.parameters, fit.pose = c.pose, fit.templateToScan = c.toScan, fit.iterations = s.iterations;
    const std::size_t n = samples.size();
    std::vector<double> all;
    std::map<hw::BodyPart, std::vector<double>> byPart;
    for (std::size_t i = 0; i < n; ++i)
        all.push_back(std::abs(s.r[i])), byPart[samples[i].part].push_back(std::abs(s.r[i]));
    fit.residuals.push_back(regionResidual("all", all));
    for (const auto& [part, a] : byPart) fit.residuals.push_back(regionResidual(regionName(part), a));
    double rms = 0;
    for (double a : all) rms += a * a / n;
    rms = std::sqrt(rms);
    fit.rms = rms;
    if (rms > o.maxRms) {
        fit.accepted = false;
        fit.issues.push_back(fmt::format("the body template does not fit: skin residual RMS {:.1f} mm (at most {:.1f})",
                                         rms * 1e3, o.maxRms * 1e3));
    }

    const hw::BodyShape shape(c.parameters, c.pose);
    const geometry::SurfaceDistance surface(scan);
    const std::vector<float>* measured = io::vertexScalar(scan, io::kMeasuredScalar);
    for (const hw::Landmark& l : shape.landmarks()) {
        const Vec3 t = c.toScan * Vec3(l.position[0], l.position[1], l.position[2]);
        const io::Vec3f q{float(t.x()), float(t.y()), float(t.z())};
        const geometry::SurfacePoint sp = surface.nearest(q);
        Vec3 on = t;
        bool onSkin = true;
        if (sp.triangle != UINT32_MAX) {
            const io::Triangle& tri = scan.triangles[sp.triangle];
            if (measured)
                onSkin = (*measured)[tri[0]] >= 0.5 && (*measured)[tri[1]] >= 0.5 && (*measured)[tri[2]] >= 0.5;
            auto P = [&](int j) {
                return openvdb::Vec3d(scan.positions[tri[j]][0], scan.positions[tri[j]][1], scan.positions[tri[j]][2]);
            };
            const openvdb::Vec3d cp =
                geometry::closestPointOnTriangle(openvdb::Vec3d(t.x(), t.y(), t.z()), P(0), P(1), P(2));
            on = Vec3(cp[0], cp[1], cp[2]);
        }
        double sum = 0;
        std::size_t near = 0;
        for (std::size_t i = 0; i < n; ++i)
            if ((samples[i].p - on).norm() < 0.05) sum += s.r[i] * s.r[i], ++near;
        FittedLandmark f{l.name, on, (on - t).norm(), near ? std::sqrt(sum / near) : kNaN, 0};
        const double local = near ? f.localRms : rms;
        f.confidence = fit.accepted ? std::exp(-local * local / (2 * o.landmarkSigma * o.landmarkSigma)) : 0;
        f.withheld = f.confidence < o.minConfidence || (onSkin && f.gap > o.maxSkinGap);
        fit.landmarks.push_back(f);
    }
    fit.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return fit;
}

} // namespace soma::fit
