// The virtual structured-light scanner: ray casting on the subject's level set, per-head range
// images, triangulation, registration errors, noise, outliers, markers and floor.
#include "hw/scanner/scanner.h"
#include "geometry/constants.h"
#include "geometry/mesh_topology.h"
#include "geometry/vec3.h"

#include <openvdb/math/Ray.h>
#include <openvdb/tools/RayIntersector.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace soma::hw {

namespace {

using Vec3 = openvdb::Vec3d;
using Ray = openvdb::math::Ray<double>;
using Intersector = openvdb::tools::LevelSetRayIntersector<openvdb::FloatGrid>;
using soma::geometry::kPi;

/// Counter-based random numbers: every pixel has its own stream, so the scan is the same
/// whatever the thread schedule. splitmix64 (Steele et al. 2014) as the mixing function.
struct PixelRandom {
    std::uint64_t state;
    PixelRandom(std::uint64_t seed, std::uint64_t head, std::uint64_t pixel)
        : state(seed * 0x9E3779B97F4A7C15ull ^ (head << 40) ^ pixel) {}
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }
    /// Standard normal by Box-Muller, redrawn beyond 3 SD (a scanner's stated accuracy bound).
    double truncatedNormal() {
        for (;;) {
            double radius = std::sqrt(-2 * std::log(uniform())); // drawn first: operand order is unspecified
            double g = radius * std::cos(2 * kPi * uniform());
            if (std::abs(g) <= 3) return g;
        }
    }
};

/// Box-Muller from a std::mt19937_64 (libstdc++'s normal_distribution is not specified by the standard).
double engineNormal(std::mt19937_64& engine) {
    auto u = [&] { return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53; };
    double u1 = u(), u2 = u();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

struct Registration {
    openvdb::Mat3d rotation = openvdb::Mat3d::identity();
    Vec3 centre, translation;
    Vec3 apply(const Vec3& p) const { return rotation * (p - centre) + centre + translation; }
};

/// Three standard normals, drawn z first: the order GCC evaluated Vec3's constructor arguments
/// in before the draw was sequenced (the order of arguments is unspecified, and clang takes x
/// first), so that every compiler gives the scans GCC gave.
Vec3 engineNormal3(std::mt19937_64& engine) {
    double z = engineNormal(engine);
    double y = engineNormal(engine);
    double x = engineNormal(engine);
    return Vec3(x, y, z);
}

Registration drawRegistration(std::mt19937_64& engine, const ScannerParameters& sp, const Vec3& centre, double reach,
                              double& bound) {
    Vec3 axis = engineNormal3(engine);
    double angle = sp.registrationRotationDeg * kPi / 180 * engineNormal(engine);
    Registration r;
    if (axis.length() > 1e-9) r.rotation = openvdb::math::rotation<openvdb::Mat3d>(axis.unit(), angle);
    r.centre = centre;
    r.translation = engineNormal3(engine) * sp.registrationTranslation;
    bound = r.translation.length() + std::abs(angle) * reach;
    return r;
}

struct Pixel {
    bool valid = false, outlier = false, floor = false;
    Vec3 point, normal;
    float gray = 0, sd = 0;
};

struct HeadFrame {
    Vec3 camera, projector, forward, right, up;
};

/// The point a camera pixel measures, or an invalid pixel.
class HeadCamera {
public:
    HeadCamera(const openvdb::FloatGrid& grid, const ScannerParameters& sp, const HeadFrame& frame,
               const std::vector<Landmark>& landmarks, std::uint64_t seed, std::uint64_t head)
        : intersector_(grid), sp_(sp), f_(frame), landmarks_(landmarks), seed_(seed), head_(head),
          cosLimit_(std::cos(sp.grazingLimitDeg * kPi / 180)) {}

    Pixel measure(int row, int col) const {
        Pixel px;
        Vec3 dir = rayDirection(row, col);
        PixelRandom rnd(seed_, head_, static_cast<std::uint64_t>(row) * 65536 + col);
        Vec3 hit, normal;
        double t = 0;
        Ray ray(f_.camera, dir, 1e-3, 10.0);
        bool body = intersector_.intersectsWS(ray, hit, normal, t);
        double tFloor = sp_.floor && dir[2] < 0 ? -f_.camera[2] / dir[2] : 1e30;
        Vec3 floorHit = f_.camera + dir * tFloor;
        bool floor = tFloor < 1e29 && (!body || tFloor < t) && std::hypot(floorHit[0], floorHit[1]) < sp_.floorRadius;
        if (floor)
            hit = floorHit, normal = Vec3(0, 0, 1), t = tFloor;
        else if (!body)
            return px;
        normal.normalize();
        double cosCamera = -dir.dot(normal);
        if (cosCamera < cosLimit_) return px;
        if (!projectorSees(hit, normal, floor)) return px;
        px.valid = true, px.floor = floor, px.normal = normal;
        double grazing = (1 - cosCamera) / (1 - cosLimit_);
        double range = std::clamp((t - 0.8) / 1.2, 0.0, 1.0);
        px.sd = static_cast<float>(sp_.noiseMin +
                                   (sp_.noiseMax - sp_.noiseMin) * std::clamp(0.65 * grazing + 0.35 * range, 0.0, 1.0));
        px.point = hit + dir * (px.sd * rnd.truncatedNormal());
        if (rnd.uniform() < sp_.outlierFraction) {
            double jump = 0.02 + 0.13 * rnd.uniform();
            px.point = hit + dir * (rnd.uniform() < 0.5 ? -jump : jump);
            px.outlier = true;
        }
        px.gray = static_cast<float>(floor ? sp_.floorGray : albedo(hit) * (0.55 + 0.45 * cosCamera));
        px.gray = std::clamp(px.gray + static_cast<float>(0.01 * rnd.truncatedNormal()), 0.0f, 1.0f);
        return px;
    }

private:
    Vec3 rayDirection(int row, int col) const {
        double tanV = std::tan(0.5 * sp_.fieldOfViewDeg * kPi / 180);
        double tanH = tanV * sp_.imageWidth / sp_.imageHeight;
        double x = (2.0 * (col + 0.5) / sp_.imageWidth - 1) * tanH,
               y = (1 - 2.0 * (row + 0.5) / sp_.imageHeight) * tanV;
        return (f_.forward + f_.right * x + f_.up * y).unit();
    }

    // Structured light needs the projector's pattern on the point: a second ray.
    bool projectorSees(const Vec3& hit, const Vec3& normal, bool floor) const {
        Vec3 toPoint = hit - f_.projector;
        double distance = toPoint.length();
        toPoint /= distance;
        if (-toPoint.dot(normal) < cosLimit_) return false;
        Vec3 blocker;
        double t = 0;
        Vec3 n;
        Ray ray(f_.projector, toPoint, 1e-3, distance + 1.0);
        if (!intersector_.intersectsWS(ray, blocker, n, t)) return true; // only the floor can be missed
        return t > distance - (floor ? 1e-3 : 2e-3);
    }

    double albedo(const Vec3& p) const {
        double r2 = 0.25 * sp_.markerDiameter * sp_.markerDiameter;
        for (const Landmark& l : landmarks_)
            if ((p - l.position).lengthSqr() < r2) return sp_.markerGray;
        return sp_.skinGray;
    }

    mutable Intersector intersector_; // its search state is per call; one copy per task
    const ScannerParameters& sp_;
    HeadFrame f_;
    const std::vector<Landmark>& landmarks_;
    std::uint64_t seed_, head_;
    double cosLimit_;
};

std::vector<HeadFrame> headFrames(const ScannerParameters& sp, double subjectHeight) {
    std::vector<HeadFrame> frames;
    for (int c = 0; c < sp.columns; ++c) {
        double angle = 2 * kPi * (c + 0.5) / sp.columns;
        Vec3 radial(std::cos(angle), std::sin(angle), 0);
        for (double h : sp.headHeights) {
            HeadFrame f;
            f.camera = radial * sp.columnDistance + Vec3(0, 0, h);
            // Each head aims at the body a little towards the middle of its height range.
            double aim = std::clamp(h, 0.35 * subjectHeight, 0.8 * subjectHeight);
            f.forward = (Vec3(0, 0, aim) - f.camera).unit();
            f.right = f.forward.cross(Vec3(0, 0, 1)).unit();
            f.up = f.right.cross(f.forward);
            f.projector = f.camera + f.up * sp.baseline;
            frames.push_back(f);
        }
    }
    return frames;
}

void validate(const ScannerParameters& sp) {
    if (sp.columns < 1 || sp.headHeights.empty())
        throw std::invalid_argument("scanner needs at least one column and one head");
    if (sp.imageWidth < 2 || sp.imageHeight < 2 || sp.imageWidth > 8192 || sp.imageHeight > 8192)
        throw std::invalid_argument("scanner image size must be within 2-8192 pixels");
    if (!(sp.noiseMin >= 0 && sp.noiseMax >= sp.noiseMin))
        throw std::invalid_argument("scanner noise: need 0 <= min <= max");
    if (!(sp.columnDistance > 0.3))
        throw std::invalid_argument("scanner columns must stand more than 0.3 m from the subject");
    for (double f : {sp.badTriangleFraction, sp.nonManifoldFraction, sp.duplicateVertexFraction})
        if (!(f >= 0 && f <= 0.1))
            throw std::invalid_argument("scanner defect fractions must be within 0-0.1 of the triangles");
}

/// Appends one head's range image as vertices and grid triangles.
void appendRangeImage(const std::vector<Pixel>& image, const ScannerParameters& sp, const Registration& reg, int head,
                      const Vec3& camera, Scan& scan) {
    io::Mesh& m = scan.mesh;
    const int w = sp.imageWidth, h = sp.imageHeight;
    std::vector<std::int64_t> index(image.size(), -1);
    for (std::size_t i = 0; i < image.size(); ++i) {
        const Pixel& px = image[i];
        if (!px.valid) continue;
        index[i] = static_cast<std::int64_t>(m.positions.size());
        Vec3 p = reg.apply(px.point), n = reg.rotation * px.normal;
        m.positions.push_back(geometry::toVec3f(p));
        m.normals.push_back(geometry::toVec3f(n));
        m.gray.push_back(px.gray);
        m.labels.push_back(px.floor ? -1 : head);
        m.scalars["noise_sd"].push_back(px.sd);
        m.scalars["outlier"].push_back(px.outlier ? 1.0f : 0.0f);
        m.scalars["floor"].push_back(px.floor ? 1.0f : 0.0f);
        scan.outliers += px.outlier;
        scan.floorPoints += px.floor;
        ++scan.heads[head].points;
    }
    auto edgeOk = [&](std::int64_t a, std::int64_t b) {
        const io::Vec3f &p = m.positions[a], &q = m.positions[b];
        double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
        return dx * dx + dy * dy + dz * dz < sp.maxEdge * sp.maxEdge;
    };
    auto add = [&](std::int64_t a, std::int64_t b, std::int64_t c) {
        if (a < 0 || b < 0 || c < 0 || !edgeOk(a, b) || !edgeOk(b, c) || !edgeOk(c, a)) return;
        // Wind counter-clockwise as seen from the camera (the outside of the surface).
        const io::Vec3f &pa = m.positions[a], &pb = m.positions[b], &pc = m.positions[c];
        Vec3 A = geometry::toVec3d(pa), B = geometry::toVec3d(pb), C = geometry::toVec3d(pc);
        if ((B - A).cross(C - A).dot(camera - A) < 0) std::swap(b, c);
        m.triangles.push_back({std::uint32_t(a), std::uint32_t(b), std::uint32_t(c)});
    };
    for (int r = 0; r + 1 < h; ++r)
        for (int c = 0; c + 1 < w; ++c) {
            std::int64_t i00 = index[r * w + c], i01 = index[r * w + c + 1], i10 = index[(r + 1) * w + c],
                         i11 = index[(r + 1) * w + c + 1];
            if (i00 >= 0 && i11 >= 0)
                add(i00, i10, i11), add(i00, i11, i01);
            else if (i01 >= 0 && i10 >= 0)
                add(i00, i10, i01), add(i01, i10, i11);
        }
}

// --- merge defects -------------------------------------------------------------------------

Vec3 vertexAt(const io::Mesh& m, std::uint32_t v) { return geometry::toVec3d(m.positions[v]); }

/// A new vertex at `p` with the attributes of vertex `like`.
std::uint32_t appendVertexLike(io::Mesh& m, std::uint32_t like, const Vec3& p) {
    m.positions.push_back(geometry::toVec3f(p));
    m.normals.push_back(m.normals[like]);
    m.gray.push_back(m.gray[like]);
    m.labels.push_back(m.labels[like]);
    for (auto& [name, values] : m.scalars) values.push_back(values[like]);
    return static_cast<std::uint32_t>(m.positions.size() - 1);
}

/// How many triangles use each edge of `candidates` (one pass over the mesh).
std::unordered_map<std::uint64_t, int> edgeUses(const io::Mesh& m, const std::vector<std::uint32_t>& candidates) {
    std::unordered_map<std::uint64_t, int> uses;
    for (std::uint32_t t : candidates)
        for (int e = 0; e < 3; ++e) uses[geometry::triangleEdgeKey(m.triangles[t], e)] = 0;
    for (const io::Triangle& t : m.triangles)
        for (int e = 0; e < 3; ++e)
            if (auto it = uses.find(geometry::triangleEdgeKey(t, e)); it != uses.end()) ++it->second;
    return uses;
}

/// On a patch border edge (b, a) of triangle (a, b, c): a sliver pointing off the border, a
/// zero-area triangle through the edge's midpoint, or a triangle with a repeated index, in turn;
/// what a range-image triangulation leaves at grazing borders and a careless export keeps.
void addBadTriangle(io::Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::size_t kind) {
    Vec3 pa = vertexAt(m, a), pb = vertexAt(m, b), mid = 0.5 * (pa + pb), edge = pb - pa;
    if (kind % 3 == 2) {
        m.triangles.push_back({b, a, a});
        return;
    }
    Vec3 away = mid - vertexAt(m, c);
    if (edge.lengthSqr() > 0) away -= edge * (away.dot(edge) / edge.lengthSqr());
    double height = kind % 3 == 0 ? 0.004 * edge.length() : 0; // 0.4% of the edge: a sliver by any criterion
    Vec3 tip = away.length() > 0 ? mid + away.unit() * height : mid;
    m.triangles.push_back({b, a, appendVertexLike(m, a, tip)});
}

/// Vertices of other heads (not the floor) within `radius` of `p`: the nearest, or -1.
class OverlapFinder {
public:
    OverlapFinder(const io::Mesh& m, const std::vector<Vec3>& queries, double radius) : m_(m), radius_(radius) {
        for (const Vec3& q : queries)
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dz = -1; dz <= 1; ++dz)
                        cells_[key(openvdb::Coord::floor(q / radius) + openvdb::Coord(dx, dy, dz))];
        for (std::uint32_t v = 0; v < m.vertexCount(); ++v)
            if (auto it = cells_.find(key(openvdb::Coord::floor(vertexAt(m, v) / radius))); it != cells_.end())
                it->second.push_back(v);
    }
    std::int64_t nearestOtherHead(const Vec3& p, std::int32_t head) const {
        std::int64_t best = -1;
        double bestDistance = radius_;
        auto it = cells_.find(key(openvdb::Coord::floor(p / radius_)));
        if (it == cells_.end()) return -1;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    auto cell = cells_.find(key(openvdb::Coord::floor(p / radius_) + openvdb::Coord(dx, dy, dz)));
                    if (cell == cells_.end()) continue;
                    for (std::uint32_t v : cell->second) {
                        double d = (vertexAt(m_, v) - p).length();
                        if (m_.labels[v] >= 0 && m_.labels[v] != head && d < bestDistance) bestDistance = d, best = v;
                    }
                }
        return best;
    }

private:
    static std::uint64_t key(const openvdb::Coord& c) {
        return (std::uint64_t(c.x() + (1 << 20)) << 42) | (std::uint64_t(c.y() + (1 << 20)) << 21) |
               std::uint64_t(c.z() + (1 << 20));
    }
    const io::Mesh& m_;
    double radius_;
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

/// Adds the merge defects of ScannerParameters at seeded random places: bad triangles on
/// border edges, fins on interior edges where another head's patch overlaps, doubled vertices.
void addMergeDefects(Scan& scan, const ScannerParameters& sp, std::uint64_t seed) {
    io::Mesh& m = scan.mesh;
    const std::size_t triangles = m.triangleCount();
    if (triangles == 0) return;
    auto wanted = [&](double fraction) {
        return static_cast<std::size_t>(std::llround(std::max(0.0, fraction) * triangles));
    };
    const std::size_t bad = wanted(sp.badTriangleFraction), fins = wanted(sp.nonManifoldFraction),
                      doubles = wanted(sp.duplicateVertexFraction);
    std::mt19937_64 engine(seed ^ 0xD1B54A32D192ED03ull); // its own stream: the scan itself does not change
    auto draw = [&](std::size_t n) {
        std::vector<std::uint32_t> t(n);
        for (std::uint32_t& i : t) i = static_cast<std::uint32_t>(engine() % triangles);
        return t;
    };
    // Most triangles are interior and a border is a few percent of them: draw plenty.
    std::vector<std::uint32_t> badCandidates = draw(40 * bad), finCandidates = draw(8 * fins),
                               doubleCandidates = draw(doubles);
    std::vector<std::uint32_t> all(badCandidates);
    all.insert(all.end(), finCandidates.begin(), finCandidates.end());
    std::unordered_map<std::uint64_t, int> uses = edgeUses(m, all);
    std::unordered_set<std::uint64_t> changed; // one defect per edge
    for (std::uint32_t t : badCandidates)
        for (int e = 0; e < 3 && scan.badTriangles < bad; ++e) {
            io::Triangle tri = m.triangles[t];
            std::uint64_t k = geometry::triangleEdgeKey(tri, e);
            // Within one head's patch (not across the floor's edge), so the new vertex's attributes hold.
            if (uses[k] != 1 || m.labels[tri[e]] != m.labels[tri[(e + 1) % 3]] || !changed.insert(k).second) continue;
            addBadTriangle(m, tri[e], tri[(e + 1) % 3], tri[(e + 2) % 3], scan.badTriangles++);
            break;
        }
    std::vector<Vec3> midpoints;
    for (std::uint32_t t : finCandidates)
        midpoints.push_back(0.5 * (vertexAt(m, m.triangles[t][0]) + vertexAt(m, m.triangles[t][1])));
    OverlapFinder overlap(m, midpoints, 0.006);
    for (std::size_t i = 0; i < finCandidates.size() && scan.nonManifoldEdges < fins; ++i) {
        io::Triangle tri = m.triangles[finCandidates[i]];
        std::uint64_t k = geometry::edgeKey(tri[0], tri[1]);
        if (uses[k] != 2 || m.labels[tri[0]] < 0 || changed.count(k)) continue;
        std::int64_t other = overlap.nearestOtherHead(midpoints[i], m.labels[tri[0]]);
        if (other < 0) continue;
        changed.insert(k);
        m.triangles.push_back({tri[1], tri[0], std::uint32_t(other)});
        ++scan.nonManifoldEdges;
    }
    std::unordered_set<std::uint32_t> doubled;
    for (std::uint32_t t : doubleCandidates) {
        std::uint32_t v = m.triangles[t][0];
        if (!doubled.insert(v).second) continue;
        m.triangles[t][0] = appendVertexLike(m, v, vertexAt(m, v)); // the float position is copied exactly
        ++scan.duplicateVertices;
    }
}

} // namespace

Scan scanSubject(Subject& subject, const ScannerParameters& sp, std::uint64_t seed) {
    validate(sp);
    openvdb::FloatGrid::ConstPtr grid = subjectLevelSet(subject, 0.003);
    double height = subject.stature > 0 ? subject.stature : 1.7;
    std::vector<HeadFrame> frames = headFrames(sp, height);
    std::mt19937_64 engine(seed);
    Scan scan;
    scan.heads.resize(frames.size());
    Vec3 centre(0, 0, 0.5 * height);
    for (std::size_t h = 0; h < frames.size(); ++h) {
        ScanHead& head = scan.heads[h];
        head.camera = frames[h].camera, head.projector = frames[h].projector, head.forward = frames[h].forward;
        Registration reg = drawRegistration(engine, sp, centre, 0.5 * height + 0.5, head.registrationBound);
        std::vector<Pixel> image(static_cast<std::size_t>(sp.imageWidth) * sp.imageHeight);
        tbb::parallel_for(tbb::blocked_range<int>(0, sp.imageHeight, 8), [&](const tbb::blocked_range<int>& rows) {
            HeadCamera camera(*grid, sp, frames[h], subject.landmarks, seed, h);
            for (int r = rows.begin(); r != rows.end(); ++r)
                for (int c = 0; c < sp.imageWidth; ++c)
                    image[std::size_t(r) * sp.imageWidth + c] = camera.measure(r, c);
        });
        appendRangeImage(image, sp, reg, static_cast<int>(h), frames[h].camera, scan);
    }
    addMergeDefects(scan, sp, seed);
    return scan;
}

} // namespace soma::hw
