// The built-in body's landmarks: where each is on the implicit surface (the extreme of the
// surface along a direction, or a level's crossing), in the posture it was built in.
#include "hw/subjects/body_model.h"

namespace soma::hw {

std::vector<Landmark> BodyShape::Impl::landmarks() const {
    std::vector<Landmark> out;
    auto f = [&](const Vec3& p) { return distance(p); };
    auto project = [&](const std::string& name, const Vec3& origin, const Vec3& dir, double maxT = 1.0) {
        if (std::optional<double> t = firstCrossing(f, origin, dir.unit(), maxT))
            out.push_back({name, origin + dir.unit() * *t});
    };
    const char* sfx[2] = {"_l", "_r"};
    project("vertex", head.skull.centre + Vec3(0, 0, 0.3), Vec3(0, 0, -1));
    project("cervicale", Vec3(0, -0.6, Z(pr.cervicale)), Vec3(0, 1, 0));
    project("navel", Vec3(0, 0.8, zWaist), Vec3(0, -1, 0));
    if (std::optional<Vec3> c = crotch()) out.push_back({"crotch", *c});
    for (int s = 0; s < 2; ++s) {
        std::string x = sfx[s];
        double sd = side(s);
        project("acromion" + x, Vec3(sd * (bp.shoulderBreadth / 2 - 0.01), -0.01, Z(pr.acromion) + 0.3),
                Vec3(0, 0, -1));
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
std::optional<Vec3> BodyShape::Impl::extremeAlong(const std::vector<Vec3>& origins, const Vec3& dir,
                                                  double maxT) const {
    std::vector<Vec3> hits;
    for (const Vec3& o : origins)
        if (std::optional<double> t = firstCrossing([&](const Vec3& p) { return distance(p); }, o, dir, maxT))
            hits.push_back(o + dir * *t);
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
    for (double dz = 0; dz <= 0.03; dz += 0.0005)
        origins.push_back(Vec3(0, skull.centre[1] + 0.5, skull.centre[2] + dz));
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
// trunk forward, so joined hands in front of the belly do not catch the ray. Where that point lies
// outside a trunk narrower than the survey's pelvis (an ANSUR draw's, 0.12 m wide either side at
// 0.966 m, gave no landmark), the ray starts at the same 0.88 of the trunk's own half breadth.
std::optional<Vec3> BodyShape::Impl::iliospinale(int s) const {
    double z = Z(pr.iliospinale);
    Vec3 inside(side(s) * pr.spinaleHalfBreadth * H, pchip(trunk.loft.z, trunk.loft.yc, z), z);
    if (distance(inside) >= 0) inside[0] = side(s) * 0.88 * pchip(trunk.loft.z, trunk.loft.a, z);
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

} // namespace soma::hw
