#pragma once
/// \file body_model.h
/// \brief Internal to the built-in body (hw/subjects/body.cpp builds and calibrates it,
/// body_landmarks.cpp finds its landmarks): the signed-distance primitives it is made of and
/// BodyShape::Impl. Not a public API; use hw/subjects/body.h.

#include "hw/subjects/body.h"
#include "geometry/constants.h"
#include "geometry/hull2d.h"
#include "hw/subjects/sdf_primitives.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace soma::hw {
namespace body_model {

using sdf::Vec3;
using soma::geometry::kPi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline double deg(double d) { return d * kPi / 180.0; }

/// Ramanujan's ellipse perimeter for semi-axes 1 and q.
inline double unitEllipsePerimeter(double q) { return kPi * (3 * (1 + q) - std::sqrt((3 + q) * (1 + 3 * q))); }

/// Monotone cubic (Fritsch-Carlson) through (x[i], y[i]); x ascending. Clamps outside.
double pchip(const std::vector<double>& x, const std::vector<double>& y, double t);

/// The trunk: elliptic horizontal sections at key levels, interpolated, flat-capped (the caps
/// hide inside the pelvis and shoulder-girdle ellipsoids).
struct Loft {
    std::vector<double> z, a, b, yc; ///< level (m), half breadth, half depth, AP centre
    double operator()(const Vec3& p) const {
        double zc = std::clamp(p[2], z.front(), z.back());
        double d2 = sdf::ellipse(p[0], p[1] - pchip(z, yc, zc), pchip(z, a, zc), pchip(z, b, zc));
        double dz = std::max(p[2] - z.back(), z.front() - p[2]);
        return std::hypot(std::max(d2, 0.0), std::max(dz, 0.0)) + std::min(std::max(d2, dz), 0.0);
    }
};

struct Arm {
    Vec3 shoulder, elbow, wrist;
    sdf::RoundCone upper1, upper2, fore1, fore2;
    sdf::Ellipsoid hand;
    /// The fingers: a capsule inside the hand ending at its tip. An ellipsoid as flat as a hand
    /// ends in a 2 mm radius edge; a fingertip is rounder (about 8 mm), which a skin dot needs.
    sdf::RoundCone fingers;
    double handDistance(const Vec3& p) const { return std::min(hand(p), fingers(p)); }
    double operator()(const Vec3& p) const {
        // Cones meeting mid-segment share their end sphere: plain min keeps the radius there.
        double d = std::min(upper1(p), upper2(p));
        d = sdf::smoothMin(d, fore1(p), 0.012);
        d = std::min(d, fore2(p));
        return sdf::smoothMin(d, handDistance(p), 0.012);
    }
};

/// The thigh is narrower side to side than front to back: its cone is evaluated with x
/// stretched about the hip joint (the distance is scaled back, slightly underestimated).
constexpr double kThighAspect = 0.85;

struct Leg {
    Vec3 hip, knee, ankle;
    sdf::RoundCone thigh; ///< in the stretched frame around `hip`
    sdf::RoundCone shank1, shank2;
    sdf::RoundBox foot;
    double thighDistance(const Vec3& p) const {
        Vec3 q = p - hip;
        q[0] /= kThighAspect;
        return thigh(hip + q) * kThighAspect;
    }
    double operator()(const Vec3& p) const {
        double d = sdf::smoothMin(thighDistance(p), shank1(p), 0.015);
        d = std::min(d, shank2(p));
        return sdf::smoothMin(d, foot(p), 0.03);
    }
};

struct Head {
    sdf::Ellipsoid skull, jaw, nose;
    sdf::RoundCone neck;
    double operator()(const Vec3& p) const {
        double d = sdf::smoothMin(skull(p), jaw(p), 0.03);
        d = sdf::smoothMin(d, nose(p), 0.01);
        return sdf::smoothMin(d, neck(p), 0.03);
    }
};

struct Trunk {
    Loft loft;
    sdf::Ellipsoid pelvis, girdle, breastL, breastR, belly, buttockL, buttockR;
    sdf::RoundCone shoulderL, shoulderR;
    double blend = 0.04;
    double operator()(const Vec3& p) const {
        double d = sdf::smoothMin(loft(p), pelvis(p), blend);
        d = sdf::smoothMin(d, girdle(p), 0.04);
        d = sdf::smoothMin(d, std::min(shoulderL(p), shoulderR(p)), 0.03);
        d = sdf::smoothMin(d, std::min(breastL(p), breastR(p)), 0.03);
        d = sdf::smoothMin(d, belly(p), 0.05 + 0.04 * blend);
        return sdf::smoothMin(d, std::min(buttockL(p), buttockR(p)), 0.04);
    }
};

/// A sphere enclosing a group of primitives: beyond it (plus the blend width) the group
/// cannot change the union, so its primitives need not be evaluated.
struct Bound {
    Vec3 lo{1e9}, hi{-1e9};
    Vec3 centre;
    double radius = 1e9;
    void add(const Vec3& p, double r) {
        for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p[i] - r), hi[i] = std::max(hi[i], p[i] + r);
    }
    void finish() { centre = (lo + hi) * 0.5, radius = (hi - lo).length() * 0.5; }
    double lowerBound(const Vec3& p) const { return (p - centre).length() - radius; }
};

inline double maxRadius(const sdf::Ellipsoid& e) { return std::max({e.radii[0], e.radii[1], e.radii[2]}); }
inline void addCone(Bound& b, const sdf::RoundCone& c) { b.add(c.a, c.ra), b.add(c.b, c.rb); }

/// Level heights as fractions of stature (ANSUR II means / stature).
struct Proportions {
    double hip, waist, underbust, chest, axilla, acromion, cervicale, knee, ankle, trochanter;
    double headHeight, headBreadth, headLength, footLength, footBreadth, handLength, handBreadth;
    /// Bony landmarks the soft shape has no bones for. iliocristale: ANSUR II iliocristaleheight /
    /// stature (female 0.6113 SD 0.0129, male 0.6044 SD 0.0128). iliospinale: ANSUR II has no
    /// anterior-superior-iliac-spine height; Ross & Wilson's Phantom (iliospinale 94.11 of stature
    /// 170.18 cm, SD 4.71) gives 0.553 for both sexes. spinaleHalfBreadth: half the ANSUR II
    /// bicristalbreadth / stature (female 0.1679, male 0.1569) times 0.88, the interspinous over the
    /// intercristal distance of the adult pelvis (about 25.5 / 29 cm).
    double iliocristale, iliospinale, spinaleHalfBreadth;
    static Proportions of(Sex sex) {
        if (sex == Sex::Female)
            return {0.512, 0.602, 0.660, 0.719, 0.761, 0.820, 0.857, 0.276,  0.039, 0.519,
                    0.130, 0.091, 0.117, 0.151, 0.057, 0.111, 0.048, 0.6113, 0.553, 0.5 * 0.88 * 0.1679};
        return {0.506, 0.602, 0.665, 0.735, 0.757, 0.820, 0.864, 0.278,  0.042, 0.513,
                0.128, 0.088, 0.114, 0.154, 0.058, 0.110, 0.050, 0.6044, 0.553, 0.5 * 0.88 * 0.1569};
    }
};

} // namespace body_model

using namespace body_model;

struct BodyShape::Impl {
    BodyParameters bp;
    Pose pose;
    Proportions pr;
    double H = 0;    ///< stature in the neutral posture
    double drop = 0; ///< pelvis drop from leg abduction
    double hipAbduction = 0, shoulderAbduction = 0;
    // Trunk sections: calibration scales the chest, waist and hip levels.
    double zBottom = 0, zHip = 0, zWaist = 0, zUnderbust = 0, zChest = 0, zAxilla = 0, zTop = 0;
    std::array<double, 3> halfBreadth{}, aspect{}; ///< chest, waist, hip
    Trunk trunk;
    Head head;
    Leg legs[2]; ///< left (-x), right (+x)
    Arm arms[2];
    double legBlend = 0.02;
    bool legsPosed = false;
    double thighScale = 1, calfScale = 1, neckScale = 1; ///< girth calibration of limb radii
    double crotchLift = 0; ///< raises the pelvis so the crotch lands at the requested height
    bool culling = false;  ///< bounds are valid (set once the shape is final)
    Bound headBound, trunkBound, armBound[2], legBound[2];

    Impl(const BodyParameters& p, const Pose& q);

    void computeBounds();

    /// smoothMin(d, f(p), k), skipping f where its bound shows it cannot matter.
    template <typename F>
    double blendIn(double d, const Bound& b, const Vec3& p, const F& f, double k) const {
        if (culling && b.lowerBound(p) >= d + k) return d;
        return sdf::smoothMin(d, f(p), k);
    }

    double crotchNow() const;

    // Thighs blended with the pelvis fill the top of the gap between them: lift the pelvis
    // until the crotch point is where it was asked for (as far as the pelvis can go).
    void calibrateCrotch();

    void validate() const;

    double Z(double fraction) const { return fraction * H - drop; }
    /// The subject faces +y, so its left side is -x (index 0 is left, 1 right).
    double side(int s) const { return s == 0 ? -1.0 : 1.0; }

    // ----- legs -----
    double hipHalfSpacing() const;
    double hipAspect() const { return bp.sex == Sex::Female ? 0.70 : 0.75; }
    /// Front-to-back semi-axis of the elliptic thigh section.
    double thighRadius() const { return thighScale * bp.thighGirth / unitEllipsePerimeter(kThighAspect); }
    double kneeRadius() const { return 0.65 * thighRadius(); }

    void buildLegs();

    // ----- trunk -----
    void initialSections();

    void buildTrunk();

    void buildBreasts(double aC, double bC);

    void buildHead();

    double noArms(const Vec3& p) const;

    // Girth of the arm-free surface at height z: convex hull of outermost points on 256 rays.
    double implicitGirth(double z) const;

    // Secant steps on each level's section size: where buttocks or thighs hide part of the
    // section, girth grows slower than the size, and a plain ratio step would crawl.
    void calibrateGirths();

    /// Girth of one closed shape's section at height z, seen from `centre` (star-shaped there).
    template <typename F>
    static double starGirth(const F& f, const Vec3& centre, double reach) {
        std::vector<std::array<double, 2>> pts;
        for (int i = 0; i < 256; ++i) {
            double th = 2 * kPi * i / 256;
            Vec3 u(std::cos(th), std::sin(th), 0);
            if (std::optional<double> r = firstCrossing(f, centre + u * reach, -u, reach))
                pts.push_back({centre[0] + u[0] * (reach - *r), centre[1] + u[1] * (reach - *r)});
        }
        return geometry::convexHullPerimeter(pts);
    }

    /// Point on a leg's axis at height z.
    Vec3 legAxisAt(const Leg& g, double z) const;

    // Thigh, calf and neck radii scaled until one leg's (the neck's) own section matches.
    void calibrateLimbs();

    std::map<std::string, double> levelsNow() const;

    // ----- arms -----
    static Vec3 limbDirection(double s, double abduction, double flexion);

    Arm makeArm(int s, const Vec3& upperDir, const Vec3& foreDir, const Vec3& handDir) const;

    Arm armAtAbduction(int s, double abduction) const;

    // Closest approach (m) of the arm's surface to the arm-free body, along the arm's axis.
    double clearance(const Arm& a) const;

    double solveAbduction(int s) const;

    /// Two-bone IK: the wrists meet in front of the belly, the elbows point out and back.
    Arm handsJoinedArm(int s) const;

    void buildArms();

    double distance(const Vec3& p) const;

    BodyPart part(const Vec3& p) const;

    /// Distance along `dir` from `origin` to the first sign change of f (either way), refined by bisection.
    template <typename F>
    static std::optional<double> firstCrossing(const F& f, const Vec3& origin, const Vec3& dir, double maxT) {
        double t = 0, v = f(origin);
        bool inside = v < 0;
        while (t < maxT) {
            double step = std::max(std::abs(v) * 0.8, 2e-4);
            double t1 = std::min(t + step, maxT), v1 = f(origin + dir * t1);
            if ((v1 < 0) != inside) {
                double lo = t, hi = t1;
                for (int i = 0; i < 40; ++i) {
                    double mid = 0.5 * (lo + hi);
                    ((f(origin + dir * mid) < 0) == inside ? lo : hi) = mid;
                }
                return 0.5 * (lo + hi);
            }
            if (t1 >= maxT) break;
            t = t1, v = v1;
        }
        return std::nullopt;
    }

    Vec3 axillaSearchStart(int s) const;

    // Landmarks found as the extreme of the surface along a direction (see landmarks()).
    std::optional<Vec3> extremeAlong(const std::vector<Vec3>& origins, const Vec3& dir, double maxT) const;
    std::optional<Vec3> glabella() const;
    std::optional<Vec3> crotch() const;
    std::optional<Vec3> dactylion(int s) const;
    std::optional<Vec3> iliospinale(int s) const;
    std::optional<Vec3> iliocristale(int s) const;
    std::optional<Vec3> footEnd(int s, double towardToes) const;

    std::vector<Landmark> landmarks() const;
};

} // namespace soma::hw
