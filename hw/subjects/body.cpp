// The built-in body's implicit shape: proportions, posture and girth calibration
// (hw/subjects/body_model.h has its primitives; body_landmarks.cpp its landmarks).
// Proportions are ANSUR II means divided by stature (scripts/ansur_stats.py prints the columns).
#include "hw/subjects/body_model.h"

#include <stdexcept>

namespace soma::hw {

/// Monotone cubic (Fritsch-Carlson) through (x[i], y[i]); x ascending. Clamps outside.
double body_model::pchip(const std::vector<double>& x, const std::vector<double>& y, double t) {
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

BodyShape::Impl::Impl(const BodyParameters& p, const Pose& q)
    : bp(p), pose(q), pr(Proportions::of(p.sex)), H(p.stature) {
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

void BodyShape::Impl::computeBounds() {
    headBound = {}, trunkBound = {};
    headBound.add(head.skull.centre, maxRadius(head.skull)), headBound.add(head.jaw.centre, maxRadius(head.jaw));
    addCone(headBound, head.neck);
    const Loft& l = trunk.loft;
    for (std::size_t i = 0; i < l.z.size(); ++i) trunkBound.add(Vec3(0, l.yc[i], l.z[i]), std::max(l.a[i], l.b[i]));
    for (const sdf::Ellipsoid* e :
         {&trunk.pelvis, &trunk.girdle, &trunk.breastL, &trunk.breastR, &trunk.belly, &trunk.buttockL, &trunk.buttockR})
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

double BodyShape::Impl::crotchNow() const {
    std::optional<double> t = firstCrossing([&](const Vec3& p) { return noArms(p); },
                                            Vec3(0, trunk.pelvis.centre[1], zBottom), Vec3(0, 0, -1), 0.5);
    return t ? zBottom - *t : zBottom;
}

void BodyShape::Impl::calibrateCrotch() {
    double target = bp.crotchHeight - drop;
    for (int iteration = 0; iteration < 6; ++iteration) {
        double error = target - crotchNow();
        if (std::abs(error) < 2e-4) break;
        crotchLift = std::clamp(crotchLift + error, 0.0, std::max(zBottom - target - 0.006, 0.0));
        buildTrunk();
    }
}

void BodyShape::Impl::validate() const {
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

double BodyShape::Impl::hipHalfSpacing() const {
    double aHip = bp.hipGirth / unitEllipsePerimeter(hipAspect());
    return 0.5 * aHip;
}

void BodyShape::Impl::buildLegs() {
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

void BodyShape::Impl::initialSections() {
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

void BodyShape::Impl::buildTrunk() {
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
        sdf::RoundCone c{Vec3(side(s) * 0.05, ycTop - 0.005, zAcromion - 0.01),
                         Vec3(side(s) * (halfB - 0.035), ycTop, zAcromion - 0.035), 0.045, 0.035};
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

void BodyShape::Impl::buildBreasts(double aC, double bC) {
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

void BodyShape::Impl::buildHead() {
    double top = H - drop, ch = pr.headHeight * H / 2;
    double ah = pr.headBreadth * H / 2, bh = pr.headLength * H / 2;
    head.skull = {Vec3(0, 0.005, top - ch), sdf::Mat3::identity(), Vec3(ah, bh, ch)};
    head.jaw = {Vec3(0, 0.005 + 0.35 * bh, top - 1.45 * ch), sdf::Mat3::identity(),
                Vec3(0.75 * ah, 0.62 * bh, 0.55 * ch)};
    // The nose's root (sellion) lies 1 cm below the glabella, the skull's most anterior level.
    head.nose = {Vec3(0, 0.005 + 0.92 * bh, top - 1.1 * ch - 0.035), sdf::Mat3::identity(), Vec3(0.012, 0.02, 0.025)};
    double rNeck = bp.neckGirth / (2 * kPi);
    head.neck = {Vec3(0, -0.012, Z(pr.cervicale) - 0.04), Vec3(0, 0.0, top - 1.8 * ch), neckScale * rNeck * 1.08,
                 neckScale * rNeck * 0.92};
}

double BodyShape::Impl::noArms(const Vec3& p) const {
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

double BodyShape::Impl::implicitGirth(double z) const {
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

void BodyShape::Impl::calibrateGirths() {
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

Vec3 BodyShape::Impl::legAxisAt(const Leg& g, double z) const {
    const Vec3& a = z > g.knee[2] ? g.hip : g.knee;
    const Vec3& b = z > g.knee[2] ? g.knee : g.ankle;
    double t = (z - a[2]) / (b[2] - a[2]);
    return a + (b - a) * t;
}

void BodyShape::Impl::calibrateLimbs() {
    for (int iteration = 0; iteration < 4; ++iteration) {
        std::map<std::string, double> lv = levelsNow();
        const Leg& g = legs[0];
        double thigh = starGirth([&](const Vec3& p) { return g(p); }, legAxisAt(g, lv["thigh"]), 0.3);
        double calf = starGirth([&](const Vec3& p) { return g(p); }, legAxisAt(g, lv["calf"]), 0.3);
        Vec3 neckAt = head.neck.a +
                      (head.neck.b - head.neck.a) * ((lv["neck"] - head.neck.a[2]) / (head.neck.b[2] - head.neck.a[2]));
        double neck = starGirth([&](const Vec3& p) { return head(p); }, neckAt, 0.3);
        thighScale *= bp.thighGirth / thigh, calfScale *= bp.calfGirth / calf, neckScale *= bp.neckGirth / neck;
        buildLegs();
        buildHead();
    }
}

std::map<std::string, double> BodyShape::Impl::levelsNow() const {
    const Leg& g = legs[0];
    double calf = g.ankle[2] + 0.62 * (g.knee[2] - g.ankle[2]);
    return {{"chest", zChest}, {"waist", zWaist},
            {"hip", zHip},     {"thigh", bp.crotchHeight - drop - 0.03},
            {"calf", calf},    {"neck", 0.5 * (head.neck.a[2] + head.neck.b[2])}};
}

Vec3 BodyShape::Impl::limbDirection(double s, double abduction, double flexion) {
    return Vec3(s * std::sin(abduction) * std::cos(flexion), std::sin(flexion),
                -std::cos(abduction) * std::cos(flexion))
        .unit();
}

Arm BodyShape::Impl::makeArm(int s, const Vec3& upperDir, const Vec3& foreDir, const Vec3& handDir) const {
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

Arm BodyShape::Impl::armAtAbduction(int s, double abduction) const {
    Vec3 d1 = limbDirection(side(s), abduction, deg(pose.shoulderFlexionDeg));
    Vec3 forward = Vec3(0, 1, 0) - d1 * d1[1];
    forward.normalize();
    double g = deg(pose.elbowFlexionDeg);
    Vec3 d2 = d1 * std::cos(g) + forward * std::sin(g);
    return makeArm(s, d1, d2, d2);
}

double BodyShape::Impl::clearance(const Arm& a) const {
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

double BodyShape::Impl::solveAbduction(int s) const {
    double lo = std::max(deg(pose.minShoulderAbductionDeg), deg(-10)), hi = deg(80);
    if (clearance(armAtAbduction(s, lo)) >= pose.armClearance) return lo;
    for (int i = 0; i < 30; ++i) {
        double mid = 0.5 * (lo + hi);
        (clearance(armAtAbduction(s, mid)) < pose.armClearance ? lo : hi) = mid;
    }
    return hi;
}

Arm BodyShape::Impl::handsJoinedArm(int s) const {
    double zWrist = Z(0.56);
    std::optional<double> front =
        firstCrossing([&](const Vec3& p) { return noArms(p); }, Vec3(0, 0.8, zWrist), Vec3(0, -1, 0), 0.8);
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

void BodyShape::Impl::buildArms() {
    for (int s = 0; s < 2; ++s) {
        if (pose.handsJoined) {
            arms[s] = handsJoinedArm(s);
            continue;
        }
        shoulderAbduction = std::isfinite(pose.armClearance) ? solveAbduction(s) : deg(pose.shoulderAbductionDeg);
        arms[s] = armAtAbduction(s, shoulderAbduction);
    }
}

double BodyShape::Impl::distance(const Vec3& p) const {
    double d = noArms(p);
    d = blendIn(d, armBound[0], p, arms[0], 0.012);
    return blendIn(d, armBound[1], p, arms[1], 0.012);
}

BodyPart BodyShape::Impl::part(const Vec3& p) const {
    static constexpr BodyPart parts[6] = {BodyPart::Head,     BodyPart::Trunk,   BodyPart::ArmLeft,
                                          BodyPart::ArmRight, BodyPart::LegLeft, BodyPart::LegRight};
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

BodyShape::BodyShape(const BodyParameters& parameters, const Pose& pose)
    : impl_(std::make_unique<Impl>(parameters, pose)) {}
BodyShape::~BodyShape() = default;
BodyShape::BodyShape(BodyShape&&) noexcept = default;
double BodyShape::distance(const openvdb::Vec3d& p) const { return impl_->distance(p); }
BodyPart BodyShape::part(const openvdb::Vec3d& p) const { return impl_->part(p); }
double BodyShape::partDistance(const openvdb::Vec3d& p, BodyPart part) const {
    const Impl& m = *impl_;
    switch (part) {
    case BodyPart::Head: return m.head(p);
    case BodyPart::Trunk: return m.trunk(p);
    case BodyPart::ArmLeft: return m.arms[0](p);
    case BodyPart::ArmRight: return m.arms[1](p);
    case BodyPart::LegLeft: return m.legs[0](p);
    case BodyPart::LegRight: return m.legs[1](p);
    default: return m.distance(p);
    }
}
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

} // namespace soma::hw
