// MakeHuman and SMPL bodies as subjects with ground truth.
#include "hw/subjects/mesh_subjects.h"

#include "geometry/vec3.h"
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "io/mesh_io.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace soma::hw {

namespace fs = std::filesystem;

namespace {

/// Feet on z = 0, the vertical axis through the middle of the bounding box.
void standOnFloor(io::Mesh& m) {
    float lo[3] = {1e9f, 1e9f, 1e9f}, hi[3] = {-1e9f, -1e9f, -1e9f};
    for (const io::Vec3f& p : m.positions)
        for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p[i]), hi[i] = std::max(hi[i], p[i]);
    for (io::Vec3f& p : m.positions) p = {p[0] - 0.5f * (lo[0] + hi[0]), p[1] - 0.5f * (lo[1] + hi[1]), p[2] - lo[2]};
}

// Height bands from standard proportions; arms are what reaches beyond the trunk's breadth
// above 0.65 of the stature (the SMPL bodies, the only unrigged ones, are in the T-pose; lower
// down, the hips reach beyond that breadth).
void labelByGeometry(io::Mesh& m, double stature) {
    m.labels.assign(m.vertexCount(), static_cast<std::int32_t>(BodyPart::Trunk));
    double trunkHalf = 0.105 * stature; // about half the biacromial breadth less the deltoids
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        const io::Vec3f& p = m.positions[i];
        double z = p[2] / stature, x = p[0];
        BodyPart part = BodyPart::Trunk;
        if (std::abs(x) > trunkHalf && z > 0.65)
            part = x > 0 ? BodyPart::ArmLeft : BodyPart::ArmRight;
        else if (z > 0.845)
            part = BodyPart::Head;
        else if (z < 0.47)
            part = x > 0 ? BodyPart::LegLeft : BodyPart::LegRight;
        m.labels[i] = static_cast<std::int32_t>(part);
    }
}

struct NamedVertex {
    std::string name;
    std::size_t vertex;
};

bool isArmLabel(std::int32_t l) {
    return l == std::int32_t(BodyPart::ArmLeft) || l == std::int32_t(BodyPart::ArmRight);
}

/// Trunk landmarks of a standing body that faces -y with its left at +x (MakeHuman, SMPL),
/// found from its part labels and its shape, so posed and unposed meshes get them alike:
/// - axilla: the lowest point where the arm's label meets the trunk's (the armpit's apex);
/// - acromion: the highest point of the arm within 13 cm of the axilla (the top of the
///   shoulder, lateral of the armpit: arms hang lower than it in every posture we make);
/// - nipple: the most anterior trunk point between 12 cm below and 3 cm above the axilla, 3 cm
///   or more from the midline and medial of the axilla;
/// - crotch: the lowest trunk point next to a leg within 2.5 cm of the midline.
/// A name already given (e.g. from the rig) is kept.
void addTrunkLandmarks(const io::Mesh& m, std::vector<NamedVertex>& landmarks) {
    auto has = [&](const std::string& name) {
        return std::any_of(landmarks.begin(), landmarks.end(), [&](const NamedVertex& l) { return l.name == name; });
    };
    auto part = [&](std::size_t v) { return static_cast<BodyPart>(m.labels[v]); };
    const auto& P = m.positions;
    // Vertices labelled `from` with a neighbour labelled `to`.
    auto border = [&](BodyPart from, auto&& isTo) {
        std::vector<bool> on(m.vertexCount(), false);
        for (const io::Triangle& t : m.triangles)
            for (int i = 0; i < 3; ++i)
                for (int j = 1; j < 3; ++j)
                    if (part(t[i]) == from && isTo(part(t[(i + j) % 3]))) on[t[i]] = true;
        return on;
    };
    auto lowest = [&](const std::vector<bool>& on, auto&& accept) {
        std::size_t best = SIZE_MAX;
        for (std::size_t v = 0; v < m.vertexCount(); ++v)
            if (on[v] && accept(v) && (best == SIZE_MAX || P[v][2] < P[best][2])) best = v;
        return best;
    };
    auto add = [&](const std::string& name, std::size_t v) {
        if (v != SIZE_MAX && !has(name)) landmarks.push_back({name, v});
    };
    const BodyPart arms[2] = {BodyPart::ArmLeft, BodyPart::ArmRight};
    const char* suffix[2] = {"_l", "_r"};
    for (int s = 0; s < 2; ++s) {
        const double side = s == 0 ? 1 : -1;
        std::vector<bool> armside = border(arms[s], [](BodyPart p) { return p == BodyPart::Trunk; });
        std::size_t axilla = lowest(armside, [](std::size_t) { return true; });
        if (axilla == SIZE_MAX) continue;
        const io::Vec3f& a = P[axilla];
        std::size_t acromion = SIZE_MAX, nipple = SIZE_MAX;
        for (std::size_t v = 0; v < m.vertexCount(); ++v) {
            double dx = P[v][0] - a[0], dy = P[v][1] - a[1], dz = P[v][2] - a[2];
            if (part(v) == arms[s] && dx * dx + dy * dy + dz * dz < 0.13 * 0.13 &&
                (acromion == SIZE_MAX || P[v][2] > P[acromion][2]))
                acromion = v;
            bool chest =
                part(v) == BodyPart::Trunk && dz > -0.12 && dz < 0.03 && side * P[v][0] > 0.03 && side * dx < 0;
            if (chest && (nipple == SIZE_MAX || P[v][1] < P[nipple][1])) nipple = v;
        }
        add(std::string("axilla") + suffix[s], axilla);
        add(std::string("acromion") + suffix[s], acromion);
        add(std::string("nipple") + suffix[s], nipple);
    }
    std::vector<bool> groin =
        border(BodyPart::Trunk, [](BodyPart p) { return p == BodyPart::LegLeft || p == BodyPart::LegRight; });
    add("crotch", lowest(groin, [&](std::size_t v) { return std::abs(P[v][0]) < 0.025; }));
}

/// The body's outline in its mid-sagittal plane x = 0, in 5 mm height bins: the most anterior
/// (least y) and most posterior section point per bin, NaN where the plane misses the body.
/// Arm triangles are left out, so hands joined in front do not hide the belly, and the outer
/// outline ignores what lies inside (MakeHuman's mouth).
struct MidlineOutline {
    static constexpr double kBin = 0.005; // m
    std::vector<double> front, back;      // y per bin, bin i spanning z in [i, i + 1) kBin
    std::vector<double> frontZ, backZ;    // the height of that section point
    double z(std::size_t i) const { return (double(i) + 0.5) * kBin; }
    std::size_t bin(double z) const { return std::size_t(std::clamp(z / kBin, 0.0, double(front.size() - 1))); }
};

MidlineOutline midlineOutline(const io::Mesh& m, double stature) {
    MidlineOutline o;
    std::size_t bins = std::size_t(stature / MidlineOutline::kBin) + 2;
    o.front.assign(bins, std::numeric_limits<double>::quiet_NaN());
    o.back = o.frontZ = o.backZ = o.front;
    auto recordBin = [&](std::size_t i, double y, double z) {
        if (!(y >= o.front[i])) o.front[i] = y, o.frontZ[i] = z;
        if (!(y <= o.back[i])) o.back[i] = y, o.backZ[i] = z;
    };
    auto record = [&](double y, double z) { recordBin(o.bin(z), y, z); };
    // Each triangle's piece of the section (symmetric meshes put vertices on the plane, so
    // vertices in it count, and an edge in it is a piece), sampled in every bin it spans.
    for (const io::Triangle& t : m.triangles) {
        if (isArmLabel(m.labels[t[0]]) || isArmLabel(m.labels[t[1]]) || isArmLabel(m.labels[t[2]])) continue;
        std::vector<std::array<double, 2>> ends; // (y, z)
        for (int e = 0; e < 3; ++e) {
            const io::Vec3f &p = m.positions[t[e]], &q = m.positions[t[(e + 1) % 3]];
            if (p[0] == 0)
                ends.push_back({p[1], p[2]});
            else if (q[0] != 0 && (p[0] < 0) != (q[0] < 0)) {
                double f = p[0] / (p[0] - q[0]);
                ends.push_back({p[1] + f * (q[1] - p[1]), p[2] + f * (q[2] - p[2])});
            }
        }
        if (ends.size() < 2) continue;
        const auto &a = ends[0], &b = ends[1];
        record(a[0], a[1]), record(b[0], b[1]);
        double zLo = std::min(a[1], b[1]), zHi = std::max(a[1], b[1]);
        for (std::size_t i = o.bin(zLo) + 1; i < o.bin(zHi); ++i) // bins strictly inside, at their centres
            recordBin(i, a[0] + (o.z(i) - a[1]) / (b[1] - a[1]) * (b[0] - a[0]), o.z(i));
    }
    return o;
}

/// The bin of `outline` in [zLo, zHi] with the least y, or the greatest with `posterior`;
/// SIZE_MAX when the band holds no section point.
std::size_t extremeBin(const MidlineOutline& o, const std::vector<double>& outline, double zLo, double zHi,
                       bool posterior) {
    std::size_t best = SIZE_MAX;
    for (std::size_t i = o.bin(zLo); i <= o.bin(zHi); ++i) {
        if (std::isnan(outline[i]) || o.z(i) < zLo || o.z(i) > zHi) continue;
        if (best == SIZE_MAX || (posterior ? outline[i] > outline[best] : outline[i] < outline[best])) best = i;
    }
    return best;
}

/// The bin of the front outline in [zLo, zHi] that lies deepest behind the more anterior of
/// its neighbourhoods `reach` above and below (a dent: navel, nasal root); SIZE_MAX when none
/// lies 0.5 mm or more behind both.
std::size_t deepestDent(const MidlineOutline& o, double zLo, double zHi, double reach) {
    std::size_t best = SIZE_MAX;
    double deepest = 0.0005;
    for (std::size_t i = o.bin(zLo); i <= o.bin(zHi); ++i) {
        std::size_t above = extremeBin(o, o.front, o.z(i) + 1e-4, o.z(i) + reach, false);
        std::size_t below = extremeBin(o, o.front, o.z(i) - reach, o.z(i) - 1e-4, false);
        if (std::isnan(o.front[i]) || above == SIZE_MAX || below == SIZE_MAX) continue;
        double depth = o.front[i] - std::max(o.front[above], o.front[below]);
        if (depth > deepest) deepest = depth, best = i;
    }
    return best;
}

const Landmark* findLandmark(const std::vector<Landmark>& landmarks, const std::string& name) {
    for (const Landmark& l : landmarks)
        if (l.name == name) return &l;
    return nullptr;
}

/// Midline landmarks from the outline, for a body facing -y:
/// - navel (omphalion): the deepest dent of the front outline between 0.52 and 0.70 of the
///   stature (ANSUR II omphalion height is 0.601 +- 0.013; the band keeps the crease under an
///   obese belly out), against the outline within 3 cm above and below; only on meshes that
///   model the navel as a pit (MakeHuman's is 5 mm deep on its midline; SMPL's 6,890 vertices
///   have none there, and the deepest dents of its outline are the crease under the breasts
///   and the groin: its navel is a template vertex, see smplLandmarks);
/// - cervicale: where the back outline leans forward most steeply (slope over 2 cm) between the
///   upper back's most posterior point (from axilla to acromion height) and the back of the
///   neck's most anterior point (within 0.1 of the stature above the acromion): the turn from
///   the back into the neck, where the C7 spine stands out on a real back;
/// - glabella: the most anterior point of the brow within 3 cm above the sellion, the deepest
///   dent (against 2 cm either side) within 6 cm above the nose tip, the face's most anterior point
///   between 0.03 and 0.10 of the stature below the vertex.
void addMidlineLandmarks(const io::Mesh& m, double stature, bool hasNavelPit, std::vector<Landmark>& landmarks) {
    const MidlineOutline o = midlineOutline(m, stature);
    auto add = [&](const std::string& name, bool front, std::size_t i) {
        if (i != SIZE_MAX && !findLandmark(landmarks, name))
            landmarks.push_back(
                {name, front ? openvdb::Vec3d(0, o.front[i], o.frontZ[i]) : openvdb::Vec3d(0, o.back[i], o.backZ[i])});
    };
    auto extreme = [&](const std::vector<double>& outline, double zLo, double zHi, bool posterior) {
        return extremeBin(o, outline, zLo, zHi, posterior);
    };

    if (hasNavelPit) add("navel", true, deepestDent(o, 0.52 * stature, 0.70 * stature, 0.03));

    const Landmark *acromion = findLandmark(landmarks, "acromion_l"), *axilla = findLandmark(landmarks, "axilla_l");
    if (acromion && axilla) {
        double zAcromion = acromion->position.z();
        std::size_t upperBack = extreme(o.back, axilla->position.z(), zAcromion, true);
        std::size_t nape = extreme(o.back, zAcromion, zAcromion + 0.1 * stature, false);
        std::size_t steepest = SIZE_MAX;
        double leastSlope = 0;      // dy/dz: negative where the outline leans forward going up
        const std::size_t half = 2; // bins either side: a 2 cm baseline
        for (std::size_t i = upperBack + half; upperBack != SIZE_MAX && nape != SIZE_MAX && i + half <= nape; ++i) {
            double slope = (o.back[i + half] - o.back[i - half]) / (2 * half * MidlineOutline::kBin);
            if (slope < leastSlope) leastSlope = slope, steepest = i;
        }
        add("cervicale", false, steepest);
    }

    const Landmark* vertex = findLandmark(landmarks, "vertex");
    if (!vertex) return;
    double top = vertex->position.z();
    std::size_t nose = extreme(o.front, top - 0.10 * stature, top - 0.03 * stature, false);
    if (nose == SIZE_MAX) return;
    add("glabella", true, extreme(o.front, o.z(nose) + 0.04, o.z(nose) + 0.07, false));
}

/// Stands the mesh on the floor and fills the truth. Unless `landmarks` names it, the vertex is
/// the highest point; without labels they come from the geometric rule; the trunk landmarks
/// are added from the labels.
Subject finish(io::Mesh mesh, std::string name, bool hasNavelPit, std::vector<NamedVertex> landmarks = {}) {
    standOnFloor(mesh);
    Subject s;
    s.name = std::move(name);
    std::size_t top = 0;
    for (std::size_t i = 0; i < mesh.vertexCount(); ++i)
        if (mesh.positions[i][2] > mesh.positions[top][2]) top = i;
    s.stature = mesh.positions[top][2];
    if (mesh.labels.size() != mesh.vertexCount()) labelByGeometry(mesh, s.stature);
    if (std::none_of(landmarks.begin(), landmarks.end(), [](const NamedVertex& l) { return l.name == "vertex"; }))
        landmarks.insert(landmarks.begin(), {"vertex", top});
    addTrunkLandmarks(mesh, landmarks);
    for (const NamedVertex& l : landmarks) {
        const io::Vec3f& p = mesh.positions[l.vertex];
        s.landmarks.push_back({l.name, geometry::toVec3d(p)});
    }
    addMidlineLandmarks(mesh, s.stature, hasNavelPit, s.landmarks);
    s.measurements["stature"] = s.stature;
    s.mesh = std::move(mesh);
    return s;
}

/// Every vertex of an OBJ, converted like the mesh reader does: decimetres to metres,
/// (x, y, z) y-up to (x, -z, y) z-up.
std::vector<io::Vec3f> readObjVertices(const fs::path& file) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read MakeHuman mesh " + file.string());
    std::vector<io::Vec3f> vertices;
    std::string line;
    for (std::size_t number = 1; std::getline(in, line); ++number) {
        if (line.size() < 2 || line[0] != 'v' || line[1] != ' ') continue;
        std::istringstream fields(line.substr(2));
        double x, y, z;
        if (!(fields >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
            throw std::runtime_error(file.string() + ":" + std::to_string(number) +
                                     ": expected 'v x y z' with three finite numbers");
        vertices.push_back({float(0.1 * x), float(-0.1 * z), float(0.1 * y)});
    }
    return vertices;
}

/// Adds weight * offsets of a MakeHuman target (lines "index dx dy dz", decimetres, y up) to
/// every base.obj vertex, helpers included: the rig's joints sit on the helpers.
void applyTarget(std::vector<io::Vec3f>& vertices, const fs::path& file, double weight) {
    if (weight <= 0) return;
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read MakeHuman target " + file.string());
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        std::size_t index;
        double dx, dy, dz;
        if (!(fields >> index >> dx >> dy >> dz))
            throw std::runtime_error(file.string() + ": malformed line '" + line + "'");
        if (index >= vertices.size())
            throw std::runtime_error(file.string() + ": vertex " + std::to_string(index) + " beyond base.obj's " +
                                     std::to_string(vertices.size()) + " vertices");
        io::Vec3f& p = vertices[index];
        p[0] += float(0.1 * weight * dx), p[1] += float(-0.1 * weight * dz), p[2] += float(0.1 * weight * dy);
    }
}

/// MakeHuman's macro modifier weights for one of min/average/max: a tent on [0, 1].
double levelWeight(double value, int level) {
    if (level == 0) return std::max(0.0, 1 - 2 * value);
    if (level == 2) return std::max(0.0, 2 * value - 1);
    return 1 - std::abs(2 * value - 1);
}

void applyBuild(std::vector<io::Vec3f>& vertices, const fs::path& macro, const MakeHumanBuild& build) {
    // Sex comes from the ethnic targets; the universal targets shape muscle and weight (their
    // average-average ones are empty: the base mesh is that build).
    applyTarget(vertices, macro / "caucasian-female-young.target", 1 - build.gender);
    applyTarget(vertices, macro / "caucasian-male-young.target", build.gender);
    const char* levels[3] = {"min", "average", "max"};
    for (int g = 0; g < 2; ++g) {
        double wg = g == 0 ? 1 - build.gender : build.gender;
        for (int m = 0; m < 3; ++m)
            for (int w = 0; w < 3; ++w) {
                double weight = wg * levelWeight(build.muscle, m) * levelWeight(build.weight, w);
                std::string name = std::string("universal-") + (g == 0 ? "female" : "male") + "-young-" + levels[m] +
                                   "muscle-" + levels[w] + "weight.target";
                applyTarget(vertices, macro / name, weight);
            }
    }
}

using Vec3 = Eigen::Vector3d;

Vec3 position(const io::Mesh& m, std::size_t v) { return geometry::toEigen(m.positions[v]); }
Vec3 joint(const MakeHumanBody& b, const std::string& bone) { return b.joints[b.rig.bones[b.rig.bone(bone)].head]; }

/// The skin vertex of `part` in the slice through `centre` across `axis` (3 cm thick) that
/// lies farthest along `outward`.
std::size_t extremeInSlice(const io::Mesh& m, BodyPart part, const Vec3& centre, const Vec3& axis,
                           const Vec3& outward) {
    std::size_t best = 0;
    double bestReach = -1e9;
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        Vec3 d = position(m, v) - centre;
        if (m.labels[v] != std::int32_t(part) || std::abs(d.dot(axis)) > 0.015) continue;
        if (d.dot(outward) > bestReach) bestReach = d.dot(outward), best = v;
    }
    return best;
}

Vec3 lateralTo(const Vec3& axis, double side) {
    Vec3 x(side, 0, 0);
    return (x - axis * axis.dot(x)).normalized();
}

/// Landmarks as skin vertices of the rest body: the lateral point of the elbow, wrist and ankle
/// slices, the front of the knee slice, the highest point.
std::vector<NamedVertex> makeHumanLandmarks(const MakeHumanBody& b) {
    std::vector<NamedVertex> out;
    std::size_t top = 0;
    for (std::size_t v = 0; v < b.mesh.vertexCount(); ++v)
        if (b.mesh.positions[v][2] > b.mesh.positions[top][2]) top = v;
    out.push_back({"vertex", top});
    const char* bones[2] = {".L", ".R"};
    const char* names[2] = {"_l", "_r"};
    for (int s = 0; s < 2; ++s) {
        double side = s == 0 ? 1 : -1;
        std::string x = bones[s], n = names[s];
        BodyPart arm = s == 0 ? BodyPart::ArmLeft : BodyPart::ArmRight,
                 leg = s == 0 ? BodyPart::LegLeft : BodyPart::LegRight;
        Vec3 shoulder = joint(b, "upperarm01" + x), elbow = joint(b, "lowerarm01" + x), wrist = joint(b, "wrist" + x);
        Vec3 hip = joint(b, "upperleg01" + x), knee = joint(b, "lowerleg01" + x), ankle = joint(b, "foot" + x);
        Vec3 humerus = (elbow - shoulder).normalized(), forearm = (wrist - elbow).normalized();
        Vec3 thigh = (knee - hip).normalized(), shank = (ankle - knee).normalized();
        out.push_back({"elbow" + n, extremeInSlice(b.mesh, arm, elbow, humerus, lateralTo(humerus, side))});
        out.push_back({"wrist" + n, extremeInSlice(b.mesh, arm, wrist, forearm, lateralTo(forearm, side))});
        out.push_back({"knee" + n, extremeInSlice(b.mesh, leg, knee, thigh, Vec3(0, -1, 0))}); // MakeHuman faces -y
        out.push_back({"ankle" + n, extremeInSlice(b.mesh, leg, ankle, shank, lateralTo(shank, side))});
    }
    return out;
}

/// Closest approach of the legs (m), negative where they overlap: per 1 cm band of rest height
/// between mid-thigh and the sole, the left leg's innermost x less the right's (the legs are
/// mirror images, so their fronts and backs line up). The feet count: an adducted MakeHuman
/// leg brings the feet together before the knees, and bounding the knees alone let the feet
/// pass 2 cm through each other.
double legGap(const MakeHumanBody& b, const io::Mesh& posed) {
    double zKnee = joint(b, "lowerleg01.L").z(), zTop = 0.5 * (joint(b, "upperleg01.L").z() + zKnee), zBottom = 1e9;
    for (std::size_t v = 0; v < b.mesh.vertexCount(); ++v) zBottom = std::min(zBottom, double(b.mesh.positions[v][2]));
    const int bands = std::max(1, int((zTop - zBottom) / 0.01));
    std::vector<double> leftInner(bands, 1e9), rightInner(bands, -1e9);
    for (std::size_t v = 0; v < posed.vertexCount(); ++v) {
        double zRest = b.mesh.positions[v][2];
        if (zRest < zBottom || zRest >= zTop) continue;
        int band = std::min(bands - 1, int((zRest - zBottom) / 0.01));
        double x = posed.positions[v][0];
        if (posed.labels[v] == std::int32_t(BodyPart::LegLeft)) leftInner[band] = std::min(leftInner[band], x);
        if (posed.labels[v] == std::int32_t(BodyPart::LegRight)) rightInner[band] = std::max(rightInner[band], x);
    }
    double gap = 1e9;
    for (int i = 0; i < bands; ++i)
        if (leftInner[i] < 1e8 && rightInner[i] > -1e8) gap = std::min(gap, leftInner[i] - rightInner[i]);
    return gap;
}

/// Smallest x in [lo, hi] where the non-decreasing f reaches target, to (hi - lo) / 2048.
template <class F>
double solveIncreasing(F f, double lo, double hi, double target) {
    if (f(lo) >= target) return lo;
    for (int i = 0; i < 11; ++i) {
        double mid = 0.5 * (lo + hi);
        (f(mid) < target ? lo : hi) = mid;
    }
    return hi;
}

/// Every SMPL body shares the template's topology (6,890 vertices in one order), so landmarks
/// that its shape does not show (a man's nipples, a navel without a pit) are vertex indices:
/// nipples, belly button and left wrist as published with SMPL-Anthropometry (Bojanic et al.);
/// the right wrist is the vertex nearest the left one's mirror image, the same vertex on both
/// bodies of the shared data (the published right wrist lies 4.6 cm lower on the woman in her
/// T-pose: on the other face of the forearm). Elbows, knees and ankles are left out: the shared
/// data has no joint regressor, and the published ankle vertex lies 0.057 of the stature high,
/// 7 SD above ANSUR II's lateral malleolus.
std::vector<NamedVertex> smplLandmarks(const io::Mesh& mesh, const std::string& objPath) {
    constexpr std::size_t kSmplVertices = 6890;
    if (mesh.vertexCount() != kSmplVertices)
        throw std::runtime_error(objPath + ": not an SMPL body: " + std::to_string(mesh.vertexCount()) +
                                 " vertices, expected " + std::to_string(kSmplVertices) + " (the SMPL template's)");
    return {{"nipple_l", 3042}, {"nipple_r", 6489}, {"navel", 3501}, {"wrist_l", 2241}, {"wrist_r", 5702}};
}

} // namespace

MakeHumanBody loadMakeHumanBody(const std::string& dataDir, const MakeHumanBuild& build) {
    fs::path root = fs::path(dataDir) / "makehuman";
    io::ReadOptions options;
    options.units = io::LengthUnit::Decimetre, options.up = io::UpAxis::Y, options.objGroups = {"body"};
    MakeHumanBody b;
    b.mesh = io::readMesh((root / "base.obj").string(), options);
    b.mesh.normals.clear();
    b.objVertices = readObjVertices(root / "base.obj");
    // The body group is the first vertices of base.obj, kept in order by the reader, so target,
    // joint and weight indices below its count address the same vertices.
    for (std::size_t v = 0; v < b.mesh.vertexCount(); ++v)
        for (int k = 0; k < 3; ++k)
            if (v >= b.objVertices.size() || std::abs(b.objVertices[v][k] - b.mesh.positions[v][k]) > 1e-6f)
                throw std::runtime_error((root / "base.obj").string() +
                                         ": the body group is not the first vertices of the file (vertex " +
                                         std::to_string(v) + ")");
    applyBuild(b.objVertices, root / "targets" / "macrodetails", build);
    std::copy(b.objVertices.begin(), b.objVertices.begin() + b.mesh.vertexCount(), b.mesh.positions.begin());
    b.rig =
        loadMakeHumanRig((root / "rigs" / "default.mhskel").string(), (root / "rigs" / "default_weights.mhw").string(),
                         b.objVertices.size(), b.mesh.vertexCount());
    b.joints = b.rig.joints(b.objVertices);
    b.mesh.labels = rigLabels(b.rig);
    return b;
}

io::Mesh poseMakeHumanMesh(const MakeHumanBody& body, const LimbAngles& angles, SkeletonPose* skeleton) {
    SkeletonPose pose = poseSkeleton(body.rig, body.joints, angles);
    io::Mesh posed = body.mesh;
    posed.positions = skinPositions(body.rig, body.mesh.positions, pose);
    if (skeleton) *skeleton = std::move(pose);
    return posed;
}

double makeHumanArmClearance(const MakeHumanBody& b, const io::Mesh& posed, BodyPart side) {
    std::string x = side == BodyPart::ArmLeft ? ".L" : ".R";
    Vec3 shoulder = joint(b, "upperarm01" + x), elbow = joint(b, "lowerarm01" + x);
    double upperThird = (elbow - shoulder).norm() / 3;
    Vec3 humerus = (elbow - shoulder).normalized();
    io::Mesh obstacles; // trunk and legs
    obstacles.positions = posed.positions;
    for (const io::Triangle& t : posed.triangles) {
        bool keep = true;
        for (std::uint32_t v : t)
            keep = keep && !isArmLabel(posed.labels[v]) && posed.labels[v] != std::int32_t(BodyPart::Head);
        if (keep) obstacles.triangles.push_back(t);
    }
    const double reach = 0.05;
    MeshDistance distance(obstacles, reach);
    double clearance = reach;
    for (std::size_t v = 0; v < posed.vertexCount(); ++v) {
        if (posed.labels[v] != std::int32_t(side) || (position(b.mesh, v) - shoulder).dot(humerus) < upperThird)
            continue;
        const io::Vec3f& p = posed.positions[v];
        clearance = std::min(clearance, distance.signedDistance(geometry::toVec3d(p)));
    }
    return clearance;
}

/// Signed clearance between the hands (m), negative where they overlap: the left hand's vertices
/// (beyond the wrist joint at rest) against the right hand's triangles.
double handClearance(const MakeHumanBody& b, const io::Mesh& posed) {
    auto beyondWrist = [&](std::size_t v, const std::string& x) {
        Vec3 elbow = joint(b, "lowerarm01" + x), wrist = joint(b, "wrist" + x);
        return (position(b.mesh, v) - wrist).dot((wrist - elbow).normalized()) > 0;
    };
    io::Mesh rightHand;
    rightHand.positions = posed.positions;
    for (const io::Triangle& t : posed.triangles)
        if (std::all_of(t.begin(), t.end(), [&](std::uint32_t v) {
                return posed.labels[v] == std::int32_t(BodyPart::ArmRight) && beyondWrist(v, ".R");
            }))
            rightHand.triangles.push_back(t);
    const double reach = 0.05;
    MeshDistance distance(rightHand, reach);
    double clearance = reach;
    for (std::size_t v = 0; v < posed.vertexCount(); ++v) {
        if (posed.labels[v] != std::int32_t(BodyPart::ArmLeft) || !beyondWrist(v, ".L")) continue;
        const io::Vec3f& p = posed.positions[v];
        clearance = std::min(clearance, distance.signedDistance(geometry::toVec3d(p)));
    }
    return clearance;
}

LimbAngles makeHumanPostureAngles(const MakeHumanBody& b, const std::string& name) {
    const Pose pose = posePreset(name);
    const double deepest = -0.002; // m: the most a posture may press one limb into another
    LimbAngles a;
    a.elbowFlexionDeg = pose.elbowFlexionDeg;
    if (std::isfinite(pose.kneeGap))
        a.hipAbductionDeg = solveIncreasing(
            [&](double deg) {
            LimbAngles t = a;
            t.hipAbductionDeg = deg;
            return legGap(b, poseMakeHumanMesh(b, t));
            },
            -15, 45, std::max(pose.kneeGap, deepest));
    else
        a.hipAbductionDeg = pose.hipAbductionDeg;
    if (pose.handsJoined) {
        double z = joint(b, "lowerarm01.L").z(), front = 1e9;
        for (std::size_t v = 0; v < b.mesh.vertexCount(); ++v)
            if (b.mesh.labels[v] == std::int32_t(BodyPart::Trunk) && std::abs(b.mesh.positions[v][2] - z) < 0.02)
                front = std::min(front, double(b.mesh.positions[v][1]));
        a.handsJoined = true, a.handsAt = Vec3(0, front - 0.06, z);
        a.wristGap = solveIncreasing(
            [&](double gap) {
            LimbAngles t = a;
            t.wristGap = gap;
            return handClearance(b, poseMakeHumanMesh(b, t));
            },
            0.0, 0.4, deepest);
        return a;
    }
    if (!std::isfinite(pose.armClearance)) {
        a.armAbductionDeg = pose.shoulderAbductionDeg;
        return a;
    }
    a.armAbductionDeg = solveIncreasing(
        [&](double deg) {
        LimbAngles t = a;
        t.armAbductionDeg = deg;
        io::Mesh posed = poseMakeHumanMesh(b, t);
        return std::min(makeHumanArmClearance(b, posed, BodyPart::ArmLeft),
                        makeHumanArmClearance(b, posed, BodyPart::ArmRight));
        },
        std::max(pose.minShoulderAbductionDeg, -10.0), 80, std::max(pose.armClearance, deepest));
    return a;
}

Subject makeHumanSubject(const std::string& dataDir, const MakeHumanBuild& build, const std::string& pose) {
    MakeHumanBody body = loadMakeHumanBody(dataDir, build);
    std::vector<NamedVertex> landmarks = makeHumanLandmarks(body);
    io::Mesh mesh = pose == "rest" ? body.mesh : poseMakeHumanMesh(body, makeHumanPostureAngles(body, pose));
    return finish(std::move(mesh),
                  "makehuman gender " + std::to_string(build.gender) + " muscle " + std::to_string(build.muscle) +
                      " weight " + std::to_string(build.weight) + " " + pose,
                  true, std::move(landmarks));
}

Subject smplSubject(const std::string& objPath) {
    io::ReadOptions options;
    options.up = io::UpAxis::Y;
    io::Mesh mesh = io::readMesh(objPath, options);
    mesh.normals.clear();
    std::vector<NamedVertex> landmarks = smplLandmarks(mesh, objPath);
    return finish(std::move(mesh), "smpl " + fs::path(objPath).stem().string(), false, std::move(landmarks));
}

void applyMakeHumanTarget(std::vector<io::Vec3f>& vertices, const std::string& file, double weight) {
    applyTarget(vertices, file, weight);
}

std::string findSharedData() {
    if (const char* env = std::getenv("SOMA_SHARED_DATA"))
        if (fs::is_directory(env)) return env;
    for (fs::path dir = fs::current_path(); !dir.empty(); dir = dir.parent_path()) {
        fs::path candidate = dir / ".." / "shared" / "data";
        if (fs::is_directory(candidate)) return fs::weakly_canonical(candidate).string();
        if (dir == dir.root_path()) break;
    }
    return {};
}

} // namespace soma::hw
