// The built-in body's implicit shape: proportions, posture, girth calibration and landmarks.
// Proportions are ANSUR II means divided by stature (scripts/ansur_stats.py prints the columns).
#include "hw/subjects/body.h"
#include "geometry/constants.h"

#include "geometry/hull2d.h"
#include "hw/subjects/sdf_primitives.h"

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace soma::hw {

using sdf::Vec3;

namespace {

using soma::geometry::kPi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
double deg(double d) { return d * kPi / 180.0; }

/// Ramanujan's ellipse perimeter for semi-axes 1 and q.
double unitEllipsePerimeter(double q) { return kPi * (3 * (1 + q) - std::sqrt((3 + q) * (1 + 3 * q))); }

/// Monotone cubic (Fritsch-Carlson) through (x[i], y[i]); x ascending. Clamps outside.
double pchip(const std::vector<double>& x, const std::vector<double>& y, double t) {
    std::size_t n = x.size();
    if (t <= x.front()) return y.front();
    if (t >= x.back()) return y.back();
    std::size_t i = 0;
    while (t > x[i + 1]) ++i;
    auto secant = [&](std::size_t k) { return (y[k + 1] - y[k]) / (x[k + 1] - x[k]); };
    auto slope = [&](std::size_t k) {
        if (k == 0) return secant(0);
        if (k == n - 1) return secant(n - 2);
        double d0 = secant(k - 1), d1 = secant(k);
        return d0 * d1 <= 0 ? 0.0 : 2.0 / (1.0 / d0 + 1.0 / d1);
    };
    double h = x[i + 1] - x[i], s = (t - x[i]) / h;
    double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
    double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    return h00 * y[i] + h10 * h * slope(i) + h01 * y[i + 1] + h11 * h * slope(i + 1);
}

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

double maxRadius(const sdf::Ellipsoid& e) { return std::max({e.radii[0], e.radii[1], e.radii[2]}); }
void addCone(Bound& b, const sdf::RoundCone& c) { b.add(c.a, c.ra), b.add(c.b, c.rb); }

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
            return {0.512, 0.602, 0.660, 0.719, 0.761, 0.820, 0.857, 0.276, 0.039, 0.519,
                    0.130, 0.091, 0.117, 0.151, 0.057, 0.111, 0.048, 0.6113, 0.553, 0.5 * 0.88 * 0.1679};
        return {0.506, 0.602, 0.665, 0.735, 0.757, 0.820, 0.864, 0.278, 0.042, 0.513,
                0.128, 0.088, 0.114, 0.154, 0.058, 0.110, 0.050, 0.6044, 0.553, 0.5 * 0.88 * 0.1569};
    }
};

} // namespace

struct BodyShape::Impl {
    BodyParameters bp;
    Pose pose;
    Proportions pr;
    double H = 0;          ///< stature in the neutral posture
    double drop = 0;       ///< pelvis drop from leg abduction
    double hipAbduction = 0, shoulderAbduction = 0;
    // Trunk sections: calibration scales the chest, waist and hip levels.
    double zBottom = 0, zHip = 0, zWaist = 0, zUnderbust = 0, zChest = 0, zAxilla = 0, zTop = 0;
    std::array<double, 3> halfBreadth{}, aspect{}; ///< chest, waist, hip
    Trunk trunk;
    Head head;
    Leg legs[2];  ///< left (-x), right (+x)
    Arm arms[2];
    double legBlend = 0.02;
    bool legsPosed = false;
    double thighScale = 1, calfScale = 1, neckScale = 1; ///< girth calibration of limb radii
    double crotchLift = 0;  ///< raises the pelvis so the crotch lands at the requested height
    bool culling = false;   ///< bounds are valid (set once the shape is final)
    Bound headBound, trunkBound, armBound[2], legBound[2];

    Impl(const BodyParameters& p, const Pose& q) : bp(p), pose(q), pr(Proportions::of(p.sex)), H(p.stature) {
        validate();
        buildLegs();
        initialSections();
        buildHead();
        calibrateLimbs();
        calibrateCrotch();
        calibrateGirths();
        buildArms();
        computeBounds();
    }

    void computeBounds() {
        headBound = {}, trunkBound = {};
        headBound.add(head.skull.centre, maxRadius(head.skull)), headBound.add(head.jaw.centre, maxRadius(head.jaw));
        addCone(headBound, head.neck);
        const Loft& l = trunk.loft;
        for (std::size_t i = 0; i < l.z.size(); ++i) trunkBound.add(Vec3(0, l.yc[i], l.z[i]), std::max(l.a[i], l.b[i]));
        for (const sdf::Ellipsoid* e : {&trunk.pelvis, &trunk.girdle, &trunk.breastL, &trunk.breastR, &trunk.belly,
                                        &trunk.buttockL, &trunk.buttockR})
            trunkBound.add(e->centre, maxRadius(*e));
        addCone(trunkBound, trunk.shoulderL), addCone(trunkBound, trunk.shoulderR);
        for (int s = 0; s < 2; ++s) {
            armBound[s] = {}, legBound[s] = {};
            const Arm& a = arms[s];
            for (const sdf::RoundCone* c : {&a.upper1, &a.upper2, &a.fore1, &a.fore2}) addCone(armBound[s], *c);
            armBound[s].add(a.hand.centre, maxRadius(a.hand));
            addCone(armBound[s], a.fingers);
            const Leg& g = legs[s];
            addCone(legBound[s], g.shank1), addCone(legBound[s], g.shank2);
            legBound[s].add(g.hip, g.thigh.ra / kThighAspect), legBound[s].add(g.knee, g.thigh.rb / kThighAspect);
            legBound[s].add(g.foot.centre, g.foot.half.length());
        }
        for (Bound* b : {&headBound, &trunkBound, &armBound[0], &armBound[1], &legBound[0], &legBound[1]}) b->finish();
        culling = true;
    }

    /// smoothMin(d, f(p), k), skipping f where its bound shows it cannot matter.
    template <typename F>
    double blendIn(double d, const Bound& b, const Vec3& p, const F& f, double k) const {
        if (culling && b.lowerBound(p) >= d + k) return d;
        return sdf::smoothMin(d, f(p), k);
    }

    double crotchNow() const {
        std::optional<double> t = firstCrossing([&](const Vec3& p) { return noArms(p); }, Vec3(0, trunk.pelvis.centre[1], zBottom),
                                                Vec3(0, 0, -1), 0.5);
        return t ? zBottom - *t : zBottom;
    }

    // Thighs blended with the pelvis fill the top of the gap between them: lift the pelvis
    // until the crotch point is where it was asked for (as far as the pelvis can go).
    void calibrateCrotch() {
        double target = bp.crotchHeight - drop;
        for (int iteration = 0; iteration < 6; ++iteration) {
            double error = target - crotchNow();
            if (std::abs(error) < 2e-4) break;
            crotchLift = std::clamp(crotchLift + error, 0.0, std::max(zBottom - target - 0.006, 0.0));
            buildTrunk();
        }
    }

    void validate() const {
        auto positive = [](double v, const char* what) {
            if (!(v > 0)) throw std::invalid_argument(std::string("body parameter ") + what + " must be positive");
        };
        positive(bp.stature, "stature");
        positive(bp.chestGirth, "chest girth");
        positive(bp.waistGirth, "waist girth");
        positive(bp.hipGirth, "hip girth");
        if (bp.stature < 0.8 || bp.stature > 2.4) throw std::invalid_argument("stature must be within 0.8-2.4 m");
        if (bp.adiposity < 0 || bp.adiposity > 1) throw std::invalid_argument("adiposity must be within 0-1");
        if (bp.crotchHeight < 0.35 * bp.stature || bp.crotchHeight > 0.55 * bp.stature)
            throw std::invalid_argument("crotch height must be within 0.35-0.55 of stature");
    }

    double Z(double fraction) const { return fraction * H - drop; }
    /// The subject faces +y, so its left side is -x (index 0 is left, 1 right).
    double side(int s) const { return s == 0 ? -1.0 : 1.0; }

    // ----- legs -----
    double hipHalfSpacing() const {
        double aHip = bp.hipGirth / unitEllipsePerimeter(hipAspect());
        return 0.5 * aHip;
    }
    double hipAspect() const { return bp.sex == Sex::Female ? 0.70 : 0.75; }
    /// Front-to-back semi-axis of the elliptic thigh section.
    double thighRadius() const { return thighScale * bp.thighGirth / unitEllipsePerimeter(kThighAspect); }
    double kneeRadius() const { return 0.65 * thighRadius(); }

    void buildLegs() {
        double hs = hipHalfSpacing();
        double zHipJoint = pr.trochanter * H - 0.01, zKnee = pr.knee * H, zAnkle = pr.ankle * H;
        double lt = zHipJoint - zKnee, ls = zKnee - zAnkle;
        if (!legsPosed) { // once: limb calibration rebuilds the legs in the same posture
            hipAbduction = deg(pose.hipAbductionDeg);
            if (std::isfinite(pose.kneeGap))
                hipAbduction = std::asin(std::clamp((pose.kneeGap / 2 + kThighAspect * kneeRadius() - hs) / lt, -0.5, 0.8));
            drop = (lt + ls) * (1 - std::cos(hipAbduction));
            legsPosed = true;
        }
        double rThigh = thighRadius(), rKnee = kneeRadius();
        double rTop = rThigh; // limb calibration scales it until the girth below the crotch matches
        double sH = H / 1.63;
        double rCalf = calfScale * bp.calfGirth / (2 * kPi), rAnkle = 0.52 * rCalf / calfScale;
        for (int s = 0; s < 2; ++s) {
            Leg& g = legs[s];
            Vec3 dir(side(s) * std::sin(hipAbduction), 0, -std::cos(hipAbduction));
            g.hip = Vec3(side(s) * hs, 0.0, zHipJoint - drop);
            g.knee = g.hip + dir * lt;
            g.ankle = g.knee + dir * ls;
            Vec3 calf = g.knee + dir * (0.38 * ls) - Vec3(0, 0.008, 0); // calf bulges backwards
            // The thigh's top sphere sits below the hip joint, so that above the crotch the
            // thigh rounds off inside the pelvis instead of widening the hips.
            Vec3 top = g.hip + dir * (0.06 * sH) - g.hip, kneeStretched = g.knee - g.hip;
            top[0] /= kThighAspect, kneeStretched[0] /= kThighAspect;
            g.thigh = {g.hip + top, g.hip + kneeStretched, rTop, rKnee};
            g.shank1 = {g.knee, calf, rKnee * 0.92, rCalf};
            g.shank2 = {calf, g.ankle, rCalf, rAnkle};
            double fl = pr.footLength * H, fb = pr.footBreadth * H, fh = 0.055 * sH;
            double toeOut = side(s) * deg(8); // toes turn outward: the left foot (-x) to -x
            Vec3 forward(std::sin(toeOut), std::cos(toeOut), 0);
            g.foot.axes.setColumns(forward.cross(Vec3(0, 0, 1)), forward, Vec3(0, 0, 1));
            g.foot.half = Vec3(fb / 2, fl / 2, fh / 2);
            g.foot.rounding = 0.02 * sH;
            g.foot.centre = Vec3(g.ankle[0], g.ankle[1], 0) + forward * (0.25 * fl) + Vec3(0, 0, fh / 2);
        }
    }

    // ----- trunk -----
    void initialSections() {
        zHip = Z(pr.hip);
        zBottom = std::min(bp.crotchHeight - drop + 0.02 * H, zHip - 0.01 * H);
        zWaist = Z(pr.waist);
        zUnderbust = Z(pr.underbust);
        zChest = Z(pr.chest);
        zAxilla = Z(pr.axilla);
        zTop = Z(pr.acromion) - 0.025 * H;
        aspect = {bp.sex == Sex::Female ? 0.80 : 0.85, 0.70 + 0.25 * bp.adiposity, hipAspect()};
        std::array<double, 3> girth = {bp.chestGirth, bp.waistGirth, bp.hipGirth};
        for (int i = 0; i < 3; ++i) halfBreadth[i] = girth[i] / unitEllipsePerimeter(aspect[i]);
        trunk.blend = 0.03 + 0.03 * bp.adiposity;
        buildTrunk();
    }

    void buildTrunk() {
        double aC = halfBreadth[0], bC = aC * aspect[0], aW = halfBreadth[1], bW = aW * aspect[1];
        double aH = halfBreadth[2], bH = aH * aspect[2];
        double aTop = std::min(bp.shoulderBreadth / 2 - 0.02, aC * 1.02), bTop = bC * 0.85;
        double ycW = 0.02 * bp.adiposity, ycH = -0.01, ycTop = -0.012;
        Loft& l = trunk.loft;
        l.z = {zBottom, zHip, zWaist, zUnderbust, zChest, zAxilla, zTop};
        l.a = {0.93 * aH, aH, aW, 0.4 * aW + 0.6 * aC, aC, aC, aTop};
        l.b = {0.93 * bH, bH, bW, 0.4 * bW + 0.6 * bC, bC, 0.97 * bC, bTop};
        l.yc = {ycH, ycH, ycW, 0.5 * ycW, 0, -0.004, ycTop};

        double crotch = bp.crotchHeight - drop + crotchLift;
        trunk.pelvis = {Vec3(0, ycH, zBottom), sdf::Mat3::identity(),
                        Vec3(0.85 * 0.93 * aH, 0.85 * 0.93 * bH, std::max(zBottom - crotch, 0.01))};
        trunk.girdle = {Vec3(0, ycTop, zTop), sdf::Mat3::identity(), Vec3(0.9 * aTop, 0.9 * bTop, 0.035 * H)};
        double zAcromion = Z(pr.acromion), halfB = bp.shoulderBreadth / 2;
        for (int s = 0; s < 2; ++s) {
            sdf::RoundCone c{Vec3(side(s) * 0.05, ycTop - 0.005, zAcromion - 0.01), Vec3(side(s) * (halfB - 0.035), ycTop, zAcromion - 0.035),
                             0.045, 0.035};
            (s == 0 ? trunk.shoulderL : trunk.shoulderR) = c;
        }
        buildBreasts(aC, bC);
        double fat = bp.adiposity;
        trunk.belly = {Vec3(0, ycW + bW * 0.45, zWaist - 0.03), sdf::Mat3::identity(),
                       Vec3(aW * 0.7, bW * (0.2 + 0.6 * fat), 0.13 + 0.04 * fat)};
        for (int s = 0; s < 2; ++s) {
            sdf::Ellipsoid e{Vec3(side(s) * 0.3 * aH, ycH - bH * 0.5, zHip - 0.01), sdf::Mat3::identity(),
                             Vec3(0.45 * aH, bH * 0.6, 0.10 * H / 1.63)};
            (s == 0 ? trunk.buttockL : trunk.buttockR) = e;
        }
    }

    void buildBreasts(double aC, double bC) {
        bool female = bp.sex == Sex::Female;
        for (int s = 0; s < 2; ++s) {
            sdf::Ellipsoid e;
            if (female) {
                e.centre = Vec3(side(s) * 0.5 * aC, bC - 0.03, zChest + 0.01);
                e.radii = Vec3(0.07 * aC / 0.135, 0.03 + 0.035 * bp.adiposity + 0.01, 0.065);
            } else {
                e.centre = Vec3(side(s) * 0.45 * aC, bC - 0.03, zChest + 0.03);
                e.radii = Vec3(0.085 * aC / 0.15, 0.035, 0.06);
            }
            (s == 0 ? trunk.breastL : trunk.breastR) = e;
        }
    }

    void buildHead() {
        double top = H - drop, ch = pr.headHeight * H / 2;
        double ah = pr.headBreadth * H / 2, bh = pr.headLength * H / 2;
        head.skull = {Vec3(0, 0.005, top - ch), sdf::Mat3::identity(), Vec3(ah, bh, ch)};
        head.jaw = {Vec3(0, 0.005 + 0.35 * bh, top - 1.45 * ch), sdf::Mat3::identity(), Vec3(0.75 * ah, 0.62 * bh, 0.55 * ch)};
        // The nose's root (sellion) lies 1 cm below the glabella, the skull's most anterior level.
        head.nose = {Vec3(0, 0.005 + 0.92 * bh, top - 1.1 * ch - 0.035), sdf::Mat3::identity(), Vec3(0.012, 0.02, 0.025)};
        double rNeck = bp.neckGirth / (2 * kPi);
        head.neck = {Vec3(0, -0.012, Z(pr.cervicale) - 0.04), Vec3(0, 0.0, top - 1.8 * ch), neckScale * rNeck * 1.08,
                     neckScale * rNeck * 0.92};
    }

    double noArms(const Vec3& p) const {
        // Far from the trunk's bound its lower bound stands in: nothing there needs more than the sign.
        double lbTrunk = culling ? trunkBound.lowerBound(p) : 0;
        double d = lbTrunk > 0.3 ? lbTrunk : trunk(p);
        d = blendIn(d, headBound, p, head, 0.02);
        double k = legBlend + 0.02 * bp.adiposity;
        double lb0 = culling ? legBound[0].lowerBound(p) : 0, lb1 = culling ? legBound[1].lowerBound(p) : 0;
        if (std::min(lb0, lb1) >= d + k) return d;
        int first = lb0 <= lb1 ? 0 : 1;
        double legsD = legs[first](p);
        if ((first == 0 ? lb1 : lb0) < legsD) legsD = std::min(legsD, legs[1 - first](p));
        return sdf::smoothMin(d, legsD, k);
    }

    // Girth of the arm-free surface at height z: convex hull of outermost points on 256 rays.
    double implicitGirth(double z) const {
        double yc = pchip(trunk.loft.z, trunk.loft.yc, z);
        std::vector<std::array<double, 2>> pts;
        for (int i = 0; i < 256; ++i) {
            double th = 2 * kPi * i / 256;
            Vec3 u(std::cos(th), std::sin(th), 0), c(0, yc, z);
            std::optional<double> r = firstCrossing([&](const Vec3& p) { return noArms(p); }, c + u * 0.7, -u, 0.7);
            if (r) pts.push_back({c[0] + u[0] * (0.7 - *r), c[1] + u[1] * (0.7 - *r)});
        }
        return geometry::convexHullPerimeter(pts);
    }

    // Secant steps on each level's section size: where buttocks or thighs hide part of the
    // section, girth grows slower than the size, and a plain ratio step would crawl.
    void calibrateGirths() {
        std::array<double, 3> target = {bp.chestGirth, bp.waistGirth, bp.hipGirth};
        std::array<double, 3> level = {zChest, zWaist, zHip};
        std::array<double, 3> prevSize{}, prevGirth{};
        for (int iteration = 0; iteration < 10; ++iteration) {
            double worst = 0;
            std::array<double, 3> next = halfBreadth;
            for (int i = 0; i < 3; ++i) {
                double g = implicitGirth(level[i]);
                worst = std::max(worst, std::abs(g / target[i] - 1));
                double step = halfBreadth[i] * (target[i] / g - 1);
                if (iteration > 0 && std::abs(g - prevGirth[i]) > 1e-6)
                    step = (target[i] - g) * (halfBreadth[i] - prevSize[i]) / (g - prevGirth[i]);
                next[i] = std::clamp(halfBreadth[i] + step, 0.7 * halfBreadth[i], 1.3 * halfBreadth[i]);
                prevSize[i] = halfBreadth[i], prevGirth[i] = g;
            }
            if (worst < 3e-4) break;
            halfBreadth = next;
            buildTrunk();
        }
    }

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
    Vec3 legAxisAt(const Leg& g, double z) const {
        const Vec3& a = z > g.knee[2] ? g.hip : g.knee;
        const Vec3& b = z > g.knee[2] ? g.knee : g.ankle;
        double t = (z - a[2]) / (b[2] - a[2]);
        return a + (b - a) * t;
    }

    // Thigh, calf and neck radii scaled until one leg's (the neck's) own section matches.
    void calibrateLimbs() {
        for (int iteration = 0; iteration < 4; ++iteration) {
            std::map<std::string, double> lv = levelsNow();
            const Leg& g = legs[0];
            double thigh = starGirth([&](const Vec3& p) { return g(p); }, legAxisAt(g, lv["thigh"]), 0.3);
            double calf = starGirth([&](const Vec3& p) { return g(p); }, legAxisAt(g, lv["calf"]), 0.3);
            Vec3 neckAt = head.neck.a + (head.neck.b - head.neck.a) * ((lv["neck"] - head.neck.a[2]) / (head.neck.b[2] - head.neck.a[2]));
            double neck = starGirth([&](const Vec3& p) { return head(p); }, neckAt, 0.3);
            thighScale *= bp.thighGirth / thigh, calfScale *= bp.calfGirth / calf, neckScale *= bp.neckGirth / neck;
            buildLegs();
            buildHead();
        }
    }

    std::map<std::string, double> levelsNow() const {
        const Leg& g = legs[0];
        double calf = g.ankle[2] + 0.62 * (g.knee[2] - g.ankle[2]);
        return {{"chest", zChest}, {"waist", zWaist}, {"hip", zHip}, {"thigh", bp.crotchHeight - drop - 0.03}, {"calf", calf},
                {"neck", 0.5 * (head.neck.a[2] + head.neck.b[2])}};
    }

    // ----- arms -----
    static Vec3 limbDirection(double s, double abduction, double flexion) {
        return Vec3(s * std::sin(abduction) * std::cos(flexion), std::sin(flexion), -std::cos(abduction) * std::cos(flexion)).unit();
    }

    Arm makeArm(int s, const Vec3& upperDir, const Vec3& foreDir, const Vec3& handDir) const {
        double sH = H / 1.63;
        double rUpper = 0.97 * bp.upperArmGirth / (2 * kPi), rFore = 0.97 * bp.forearmGirth / (2 * kPi);
        double rShoulder = std::max(0.04 * sH, 1.08 * rUpper), rElbow = 0.78 * rUpper, rWrist = 0.58 * rFore;
        Arm a;
        a.shoulder = Vec3(side(s) * (bp.shoulderBreadth / 2 - 0.025), 0.0, Z(pr.acromion) - 0.045);
        a.elbow = a.shoulder + upperDir * (bp.upperArmLength - 0.03);
        a.wrist = a.elbow + foreDir * bp.forearmLength;
        Vec3 mid = a.shoulder + upperDir * (0.45 * (bp.upperArmLength - 0.03));
        Vec3 foreMax = a.elbow + foreDir * (0.25 * bp.forearmLength);
        a.upper1 = {a.shoulder, mid, rShoulder, rUpper};
        a.upper2 = {mid, a.elbow, rUpper, rElbow};
        a.fore1 = {a.elbow, foreMax, rElbow, rFore};
        a.fore2 = {foreMax, a.wrist, rFore, rWrist};
        double hl = pr.handLength * H;
        // The palm faces the thigh: the hand's thin axis points medio-laterally.
        a.hand.axes = sdf::frameAlong(handDir, Vec3(1, 0, 0));
        a.hand.centre = a.wrist + handDir * (0.45 * hl);
        a.hand.radii = Vec3(0.014 * sH, 0.5 * pr.handBreadth * H, 0.5 * hl);
        double rTip = 0.6 * a.hand.radii[0];
        Vec3 tipCentre = a.hand.centre + handDir.unit() * (a.hand.radii[2] - rTip);
        a.fingers = {a.hand.centre, tipCentre, rTip, rTip};
        return a;
    }

    Arm armAtAbduction(int s, double abduction) const {
        Vec3 d1 = limbDirection(side(s), abduction, deg(pose.shoulderFlexionDeg));
        Vec3 forward = Vec3(0, 1, 0) - d1 * d1[1];
        forward.normalize();
        double g = deg(pose.elbowFlexionDeg);
        Vec3 d2 = d1 * std::cos(g) + forward * std::sin(g);
        return makeArm(s, d1, d2, d2);
    }

    // Closest approach (m) of the arm's surface to the arm-free body, along the arm's axis.
    double clearance(const Arm& a) const {
        double best = 1e9;
        // From mid upper arm down: higher up the arm always meets the shoulder.
        auto along = [&](const sdf::RoundCone& c, double from = 0.0) {
            for (int i = 0; i <= 8; ++i) {
                double t = from + (1 - from) * i / 8.0;
                best = std::min(best, noArms(c.a + (c.b - c.a) * t) - c.radiusAt(t));
            }
        };
        along(a.upper2, 0.5), along(a.fore1), along(a.fore2);
        best = std::min(best, noArms(a.hand.centre) - a.hand.radii[0]);
        return best;
    }

    double solveAbduction(int s) const {
        double lo = std::max(deg(pose.minShoulderAbductionDeg), deg(-10)), hi = deg(80);
        if (clearance(armAtAbduction(s, lo)) >= pose.armClearance) return lo;
        for (int i = 0; i < 30; ++i) {
            double mid = 0.5 * (lo + hi);
            (clearance(armAtAbduction(s, mid)) < pose.armClearance ? lo : hi) = mid;
        }
        return hi;
    }

    /// Two-bone IK: the wrists meet in front of the belly, the elbows point out and back.
    Arm handsJoinedArm(int s) const {
        double zWrist = Z(0.56);
        std::optional<double> front = firstCrossing([&](const Vec3& p) { return noArms(p); }, Vec3(0, 0.8, zWrist), Vec3(0, -1, 0), 0.8);
        double yFront = front ? 0.8 - *front : 0.2;
        double rWrist = 0.58 * 0.97 * bp.forearmGirth / (2 * kPi);
        Vec3 shoulder(side(s) * (bp.shoulderBreadth / 2 - 0.025), 0.0, Z(pr.acromion) - 0.045);
        Vec3 target(side(s) * 0.05, yFront + 0.06 + rWrist, zWrist);
        double l1 = bp.upperArmLength - 0.03, l2 = bp.forearmLength;
        Vec3 u = target - shoulder;
        double d = std::min(u.length(), 0.98 * (l1 + l2));
        u.normalize();
        double cosA = std::clamp((l1 * l1 + d * d - l2 * l2) / (2 * l1 * d), -1.0, 1.0);
        Vec3 pole = Vec3(side(s), -0.6, 0);
        Vec3 v = pole - u * pole.dot(u);
        v.normalize();
        Vec3 elbow = shoulder + (u * cosA + v * std::sqrt(1 - cosA * cosA)) * l1;
        Vec3 wrist = shoulder + u * d;
        Vec3 handDir = Vec3(-side(s), 0.5, -0.2).unit();
        return makeArm(s, (elbow - shoulder).unit(), (wrist - elbow).unit(), handDir);
    }

    void buildArms() {
        for (int s = 0; s < 2; ++s) {
            if (pose.handsJoined) {
                arms[s] = handsJoinedArm(s);
                continue;
            }
            shoulderAbduction = std::isfinite(pose.armClearance) ? solveAbduction(s) : deg(pose.shoulderAbductionDeg);
            arms[s] = armAtAbduction(s, shoulderAbduction);
        }
    }

    double distance(const Vec3& p) const {
        double d = noArms(p);
        d = blendIn(d, armBound[0], p, arms[0], 0.012);
        return blendIn(d, armBound[1], p, arms[1], 0.012);
    }

    BodyPart part(const Vec3& p) const {
        static constexpr BodyPart parts[6] = {BodyPart::Head, BodyPart::Trunk, BodyPart::ArmLeft, BodyPart::ArmRight,
                                              BodyPart::LegLeft, BodyPart::LegRight};
        const Bound* bounds[6] = {&headBound, &trunkBound, &armBound[0], &armBound[1], &legBound[0], &legBound[1]};
        double best = 1e9;
        int bestPart = 1;
        for (int i = 0; i < 6; ++i) {
            if (culling && bounds[i]->lowerBound(p) >= best) continue;
            double d = i == 0 ? head(p) : i == 1 ? trunk(p) : i < 4 ? arms[i - 2](p) : legs[i - 4](p);
            if (d < best) best = d, bestPart = i;
        }
        return parts[bestPart];
    }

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

std::vector<Landmark> BodyShape::Impl::landmarks() const {
    std::vector<Landmark> out;
    auto f = [&](const Vec3& p) { return distance(p); };
    auto project = [&](const std::string& name, const Vec3& origin, const Vec3& dir, double maxT = 1.0) {
        if (std::optional<double> t = firstCrossing(f, origin, dir.unit(), maxT)) out.push_back({name, origin + dir.unit() * *t});
    };
    const char* sfx[2] = {"_l", "_r"};
    project("vertex", head.skull.centre + Vec3(0, 0, 0.3), Vec3(0, 0, -1));
    project("cervicale", Vec3(0, -0.6, Z(pr.cervicale)), Vec3(0, 1, 0));
    project("navel", Vec3(0, 0.8, zWaist), Vec3(0, -1, 0));
    if (std::optional<Vec3> c = crotch()) out.push_back({"crotch", *c});
    for (int s = 0; s < 2; ++s) {
        std::string x = sfx[s];
        double sd = side(s);
        project("acromion" + x, Vec3(sd * (bp.shoulderBreadth / 2 - 0.01), -0.01, Z(pr.acromion) + 0.3), Vec3(0, 0, -1));
        const sdf::Ellipsoid& breast = s == 0 ? trunk.breastL : trunk.breastR;
        project("nipple" + x, Vec3(breast.centre[0], 0.8, zChest), Vec3(0, -1, 0));
        Vec3 start = axillaSearchStart(s);
        project("axilla" + x, start, Vec3(0, 0, distance(start) < 0 ? -1 : 1), 0.3);
        const Arm& a = arms[s];
        Vec3 lateral = Vec3(sd, 0, 0) - (a.elbow - a.shoulder).unit() * (a.elbow - a.shoulder).unit()[0] * sd;
        project("elbow" + x, a.elbow + lateral.unit() * 0.25, -lateral);
        Vec3 lateralFore = Vec3(sd, 0, 0) - (a.wrist - a.elbow).unit() * (a.wrist - a.elbow).unit()[0] * sd;
        project("wrist" + x, a.wrist + lateralFore.unit() * 0.25, -lateralFore);
        const Leg& g = legs[s];
        project("knee" + x, g.knee + Vec3(0, 0.4, 0), Vec3(0, -1, 0));
        project("ankle" + x, g.ankle + Vec3(sd * 0.3, 0, 0), Vec3(-sd, 0, 0));
        project("trochanterion" + x, g.hip, Vec3(sd, 0, 0), 0.5); // from inside: the hanging hand is beside it
    }
    auto add = [&](const std::string& name, const std::optional<Vec3>& p) {
        if (p) out.push_back({name, *p});
    };
    add("glabella", glabella());
    for (int s = 0; s < 2; ++s) {
        std::string x = sfx[s];
        add("dactylion" + x, dactylion(s));
        add("iliospinale" + x, iliospinale(s));
        add("iliocristale" + x, iliocristale(s));
        add("pternion" + x, footEnd(s, -1));
        add("akropodion" + x, footEnd(s, +1));
    }
    return out;
}

/// Of parallel rays (origins, unit `dir`), the first surface crossing that lies farthest against
/// `dir` (the most prominent point seen from the rays' side). On a flat face several tie within
/// 0.1 mm: the middle one of those is taken, so the point sits mid-face and does not jitter.
std::optional<Vec3> BodyShape::Impl::extremeAlong(const std::vector<Vec3>& origins, const Vec3& dir, double maxT) const {
    std::vector<Vec3> hits;
    for (const Vec3& o : origins)
        if (std::optional<double> t = firstCrossing([&](const Vec3& p) { return distance(p); }, o, dir, maxT)) hits.push_back(o + dir * *t);
    if (hits.empty()) return std::nullopt;
    double best = 1e9;
    for (const Vec3& h : hits) best = std::min(best, h.dot(dir));
    std::vector<Vec3> tied;
    for (const Vec3& h : hits)
        if (h.dot(dir) < best + 1e-4) tied.push_back(h);
    return tied[tied.size() / 2];
}

// Crotch: where a ray down the midline from the pelvis leaves the body. With the thighs touching
// (blended at the midline) it stays inside the legs down to the floor; there the crotch is the
// skin nearest, front or back, to where the midline passes from the trunk into the legs (the top
// of the thighs' contact).
std::optional<Vec3> BodyShape::Impl::crotch() const {
    const Vec3 origin(0, trunk.pelvis.centre[1], zBottom), down(0, 0, -1);
    const double reach = 0.1 * H;
    auto f = [&](const Vec3& p) { return distance(p); };
    if (std::optional<double> t = firstCrossing(f, origin, down, reach)) return origin + down * *t;
    auto inTrunk = [&](double t) { return part(origin + down * t) == BodyPart::Trunk; };
    if (!inTrunk(0) || inTrunk(reach)) return std::nullopt;
    double lo = 0, hi = reach;
    for (int i = 0; i < 40; ++i) (inTrunk(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
    const Vec3 junction = origin + down * (0.5 * (lo + hi));
    std::optional<Vec3> skin;
    for (double sign : {1.0, -1.0})
        if (std::optional<double> u = firstCrossing(f, junction, Vec3(0, sign, 0), 0.3))
            if (!skin || *u < (*skin - junction).length()) skin = junction + Vec3(0, sign, 0) * *u;
    return skin;
}

// Glabella: the most anterior point of the forehead in the mid-sagittal plane. The skull is an
// ellipsoid whose longest horizontal section (glabella-opisthocranion, where the head girth is
// taken) lies at its centre; the nose sits below, so the search band starts at the centre and
// goes up 3 cm: the forehead's most anterior point there.
std::optional<Vec3> BodyShape::Impl::glabella() const {
    const sdf::Ellipsoid& skull = head.skull;
    std::vector<Vec3> origins;
    for (double dz = 0; dz <= 0.03; dz += 0.0005) origins.push_back(Vec3(0, skull.centre[1] + 0.5, skull.centre[2] + dz));
    return extremeAlong(origins, Vec3(0, -1, 0), 0.6);
}

// Dactylion: the tip of the middle finger, the hand's point farthest from the wrist along the
// hand's long axis, which follows the arm's pose (hanging, touching, joined). A ray comes back
// up the hand's axis from beyond the fingertip. When the tip lies inside another part (the other
// hand, in the joined-hands posture) the point the ray meets is not on this hand: no dactylion,
// as an anthropometrist could not mark it either.
std::optional<Vec3> BodyShape::Impl::dactylion(int s) const {
    const sdf::Ellipsoid& hand = arms[s].hand; // the fingers' capsule ends at its tip
    Vec3 axis = hand.axes.col(2);
    Vec3 tip = hand.centre + axis * hand.radii[2];
    std::optional<double> t = firstCrossing([&](const Vec3& p) { return distance(p); }, tip + axis * 0.05, -axis, 0.1);
    if (!t) return std::nullopt;
    Vec3 p = tip + axis * (0.05 - *t);
    if (std::abs(arms[s].handDistance(p)) > 0.002) return std::nullopt;
    return p;
}

// Iliospinale (anterior superior iliac spine): the body has no pelvis bone, so the point is the
// skin in front of where the spine lies in an adult: at the Phantom height fraction, the
// interspinous half breadth from the mid-sagittal plane (Proportions). Projected from inside the
// trunk forward, so joined hands in front of the belly do not catch the ray.
std::optional<Vec3> BodyShape::Impl::iliospinale(int s) const {
    double z = Z(pr.iliospinale);
    Vec3 inside(side(s) * pr.spinaleHalfBreadth * H, pchip(trunk.loft.z, trunk.loft.yc, z), z);
    std::optional<double> t = firstCrossing([&](const Vec3& p) { return distance(p); }, inside, Vec3(0, 1, 0), 0.6);
    if (!t) return std::nullopt;
    return inside + Vec3(0, *t, 0);
}

// Iliocristale: the highest point of the iliac crest in the mid-axillary line, i.e. the side of the
// trunk at the ANSUR II height fraction in the coronal plane through the trunk's centre. Projected
// from inside outward on the arm-free trunk; where the arm lies against the trunk there (arms
// touching) the skin point is covered, cannot be marked, and is left out.
std::optional<Vec3> BodyShape::Impl::iliocristale(int s) const {
    double z = Z(pr.iliocristale);
    Vec3 centre(0, pchip(trunk.loft.z, trunk.loft.yc, z), z), out(side(s), 0, 0);
    std::optional<double> t = firstCrossing([&](const Vec3& p) { return noArms(p); }, centre, out, 0.8);
    if (!t) return std::nullopt;
    Vec3 p = centre + out * *t;
    if (std::abs(distance(p)) > 0.001) return std::nullopt;
    return p;
}

// Pternion (towardToes -1: most posterior point of the heel) and akropodion (+1: tip of the longest
// toe, the most anterior point of the foot): the foot's extreme along its long axis, on the
// vertical plane through that axis, searched over the foot's height.
std::optional<Vec3> BodyShape::Impl::footEnd(int s, double towardToes) const {
    const sdf::RoundBox& foot = legs[s].foot;
    Vec3 forward = foot.axes.col(1) * towardToes;
    double reach = foot.half[1] + 0.1;
    std::vector<Vec3> origins;
    for (double z = 0.001; z <= 2 * foot.half[2]; z += 0.0005)
        origins.push_back(Vec3(foot.centre[0], foot.centre[1], z) + forward * reach);
    return extremeAlong(origins, -forward, reach);
}

// Midway between the trunk's side and the arm's inner side at chest level. When the arm touches
// the trunk this lies in the contact, and the axilla becomes the lower end of the contact.
Vec3 BodyShape::Impl::axillaSearchStart(int s) const {
    double y = pchip(trunk.loft.z, trunk.loft.yc, zChest);
    Vec3 origin(0, y, zChest), out(side(s), 0, 0);
    std::optional<double> x1 = firstCrossing([&](const Vec3& p) { return trunk(p); }, origin, out, 0.6);
    std::optional<double> x2 = firstCrossing([&](const Vec3& p) { return arms[s](p); }, origin, out, 0.8);
    double a = x1 ? *x1 : 0.15, b = x2 && *x2 > a ? *x2 : a + 0.02;
    return origin + out * (0.5 * (a + b));
}

BodyShape::BodyShape(const BodyParameters& parameters, const Pose& pose) : impl_(std::make_unique<Impl>(parameters, pose)) {}
BodyShape::~BodyShape() = default;
BodyShape::BodyShape(BodyShape&&) noexcept = default;
double BodyShape::distance(const openvdb::Vec3d& p) const { return impl_->distance(p); }
BodyPart BodyShape::part(const openvdb::Vec3d& p) const { return impl_->part(p); }
std::vector<Landmark> BodyShape::landmarks() const { return impl_->landmarks(); }
const BodyParameters& BodyShape::parameters() const { return impl_->bp; }
const Pose& BodyShape::pose() const { return impl_->pose; }

openvdb::BBoxd BodyShape::bounds(double margin) const {
    const Impl& m = *impl_;
    double top = m.H - m.drop;
    Vec3 lo(-0.25, -0.25, 0), hi(0.25, 0.3, top);
    auto grow = [&](const Vec3& p, double r) {
        for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p[i] - r), hi[i] = std::max(hi[i], p[i] + r);
    };
    for (const Arm& a : m.arms) grow(a.wrist, m.pr.handLength * m.H + 0.05), grow(a.elbow, 0.06);
    for (const Leg& g : m.legs) grow(g.knee, 0.1), grow(g.foot.centre, m.pr.footLength * m.H * 0.6);
    for (double r : m.halfBreadth) grow(Vec3(0, 0, top / 2), r * 1.6);
    lo = lo - Vec3(margin), hi = hi + Vec3(margin);
    lo[2] = std::min(lo[2], -margin);
    return openvdb::BBoxd(lo, hi);
}

std::map<std::string, double> BodyShape::levels() const { return impl_->levelsNow(); }

// ----- presets -----

namespace {

struct NamedBody {
    const char* name;
    BodyParameters p;
};

BodyParameters female(double stature, double chest, double waist, double hip, double thigh, double calf, double arm,
                      double fore, double neck, double adiposity) {
    BodyParameters p;
    double k = stature / 1.628;
    p.sex = Sex::Female, p.stature = stature, p.chestGirth = chest, p.waistGirth = waist, p.hipGirth = hip;
    p.shoulderBreadth = 0.365 * k, p.upperArmLength = 0.311 * k, p.forearmLength = 0.241 * k, p.crotchHeight = 0.782 * k;
    p.thighGirth = thigh, p.calfGirth = calf, p.upperArmGirth = arm, p.forearmGirth = fore, p.neckGirth = neck;
    p.adiposity = adiposity;
    return p;
}

BodyParameters male(double stature, double chest, double waist, double hip, double thigh, double calf, double arm,
                    double fore, double neck, double adiposity, double shoulder) {
    BodyParameters p;
    double k = stature / 1.756;
    p.sex = Sex::Male, p.stature = stature, p.chestGirth = chest, p.waistGirth = waist, p.hipGirth = hip;
    p.shoulderBreadth = shoulder, p.upperArmLength = 0.335 * k, p.forearmLength = 0.268 * k, p.crotchHeight = 0.846 * k;
    p.thighGirth = thigh, p.calfGirth = calf, p.upperArmGirth = arm, p.forearmGirth = fore, p.neckGirth = neck;
    p.adiposity = adiposity;
    return p;
}

// Averages are the ANSUR II means; the others sit about 2 SD out on the girths.
const std::vector<NamedBody>& presets() {
    static const std::vector<NamedBody> list = {
        {"female-average", female(1.628, 0.947, 0.861, 1.021, 0.616, 0.373, 0.306, 0.264, 0.330, 0.4)},
        {"female-thin", female(1.650, 0.840, 0.690, 0.900, 0.520, 0.330, 0.255, 0.235, 0.300, 0.05)},
        {"female-obese", female(1.620, 1.120, 1.080, 1.200, 0.720, 0.420, 0.365, 0.295, 0.360, 0.9)},
        {"male-average", male(1.756, 1.059, 0.941, 1.020, 0.625, 0.392, 0.358, 0.310, 0.398, 0.35, 0.416)},
        {"male-athletic", male(1.800, 1.120, 0.840, 1.000, 0.630, 0.400, 0.400, 0.330, 0.410, 0.05, 0.445)},
        {"male-obese", male(1.750, 1.220, 1.180, 1.160, 0.700, 0.430, 0.390, 0.330, 0.440, 0.9, 0.430)},
    };
    return list;
}

struct NamedPose {
    const char* name;
    double armClearance, minAbduction, kneeGap;
    bool handsJoined;
};

// Arm and leg gaps rather than angles, so each posture means the same on every build.
const NamedPose kPoses[] = {
    {"standard", 0.015, 20, 0.10, false},     // ISO 20685 scanning posture: arms out 20 deg or more, feet apart
    {"arms-relaxed", 0.006, -10, 0.05, false}, // arms hang close to the trunk, not touching
    {"arms-touching", -0.008, -10, 0.05, false},
    {"hands-joined", kNaN, 0, 0.05, true},
    {"legs-apart", 0.015, 20, 0.25, false},
    {"legs-touching", 0.015, 20, -0.006, false},
};

} // namespace

std::vector<std::string> bodyPresetNames() {
    std::vector<std::string> names;
    for (const NamedBody& b : presets()) names.push_back(b.name);
    return names;
}

BodyParameters bodyPreset(const std::string& name) {
    std::string known;
    for (const NamedBody& b : presets()) {
        if (name == b.name) return b.p;
        known += (known.empty() ? "" : ", ") + std::string(b.name);
    }
    throw std::invalid_argument("unknown body preset '" + name + "' (presets: " + known + ")");
}

std::vector<std::string> poseNames() {
    std::vector<std::string> names;
    for (const NamedPose& p : kPoses) names.push_back(p.name);
    return names;
}

Pose posePreset(const std::string& name) {
    std::string known;
    for (const NamedPose& p : kPoses) {
        if (name == p.name) {
            Pose pose;
            pose.name = p.name;
            pose.armClearance = p.armClearance;
            pose.minShoulderAbductionDeg = p.minAbduction;
            pose.kneeGap = p.kneeGap;
            pose.handsJoined = p.handsJoined;
            return pose;
        }
        known += (known.empty() ? "" : ", ") + std::string(p.name);
    }
    throw std::invalid_argument("unknown pose '" + name + "' (poses: " + known + ")");
}

const Landmark* Subject::landmark(const std::string& name) const {
    for (const Landmark& l : landmarks)
        if (l.name == name) return &l;
    return nullptr;
}

} // namespace soma::hw
