// Landmark-based measurement kinds and the thesis's Table 1 list.
#include "nodes/measure/standard_measures.h"

#include "geometry/constants.h"
#include "geometry/hull2d.h"
#include "io/mesh_scalars.h"
#include "nodes/segment/sections.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace soma::measure {
namespace {

Point sub(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Point add(const Point& a, const Point& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Point scale(const Point& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point cross(const Point& a, const Point& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Point& a) { return std::sqrt(dot(a, a)); }
Point unit(const Point& a) {
    double n = norm(a);
    return n > 0 ? scale(a, 1 / n) : a;
}

segment::Vec3 toVec(const Point& p) { return {p[0], p[1], p[2]}; }
Point fromVec(const segment::Vec3& p) { return {p.x(), p.y(), p.z()}; }

// Where one body part meets another in a section, its run of crossings ends at the labels'
// boundary, which a segmentation draws a few mm off the skin's crease (a remesh's labels ended
// 3 mm short of the crease on both sides of an arm fused to the trunk: its girth 5.8 mm short).
// The tape lies in the crease, so each run end moves to the sharpest concave turn of the loop
// within reach. The constants are lengths on a body: a crease turns by far more than 30 degrees
// over 6 mm either side; a convex limb or trunk turns the other way. Written here: CGAL's
// detect_sharp_edges reads one edge's dihedral angle, and a remesh rounds a crease over several.
constexpr double kCreaseReach = 0.025;                   ///< m along the loop, either side of a run's end
constexpr double kCreaseWindow = 0.006;                  ///< m along the loop, either side of a candidate
constexpr double kCreaseTurn = 30 * geometry::kPi / 180; ///< radians of concave turn, at least
constexpr double kMergedGap = 0.010;                     ///< m: runs closer than this along the loop are one
constexpr double kUncreasedGap = 0.080; ///< m: a gap without creases up to this long is the run's own skin
constexpr double kEvidentSkin = 0.010;  ///< m of skin along a run, at least, for it to be its part's

/// \brief `kept` (one flag per point of the closed loop `p`) with each run's ends moved to the
/// sharpest crease on measured skin within reach; runs without one, and a loop kept whole or not
/// at all, unchanged. A remesh's fill between an arm and the trunk is a web whose turns are
/// invented: no point of fill is a crease (`measured` < 0.5; empty: all skin), and the search stops
/// at fill beyond a run's end (where a web leads to another part) but passes over the run's own.
/// With `overFill`, each run then takes the fill beyond its ends, up to kCreaseReach (a crease the
/// scanner did not see into; the caller's ellipse refit puts it on the limb's oval).
std::vector<bool> endsAtCreases(const std::vector<segment::Vec2>& p, const std::vector<float>& measured,
                                std::vector<bool> kept, bool overFill) {
    const std::size_t m = p.size();
    const std::size_t count = std::size_t(std::count(kept.begin(), kept.end(), true));
    if (m < 8 || count == 0 || count == m) return kept;
    auto next = [m](std::size_t i, int dir) { return dir > 0 ? (i + 1) % m : (i + m - 1) % m; };
    auto gapAt = [&](std::size_t i) { return (p[next(i, 1)] - p[i]).norm(); }; // segment i -> i + 1
    auto filled = [&](std::size_t i) { return !measured.empty() && measured[i] < 0.5f; };
    // Walks from i in `dir` until `length` m lie behind; stops after m steps.
    auto walk = [&](std::size_t i, int dir, double length) {
        double done = 0;
        for (std::size_t k = 0; k < m && done < length; ++k) {
            const std::size_t j = next(i, dir);
            done += gapAt(dir > 0 ? i : j), i = j;
        }
        return i;
    };
    double area = 0;
    for (std::size_t i = 0; i < m; ++i) area += p[i].x() * p[next(i, 1)].y() - p[next(i, 1)].x() * p[i].y();
    const double outward = area > 0 ? 1 : -1; // a counter-clockwise loop turns left at convex corners
    auto concaveTurn = [&](std::size_t i) {
        const segment::Vec2 in = p[i] - p[walk(i, -1, kCreaseWindow)], out = p[walk(i, 1, kCreaseWindow)] - p[i];
        return -outward * std::atan2(in.x() * out.y() - in.y() * out.x(), in.dot(out));
    };
    // The sharpest concave turn on skin within reach of a run's `end`, if one turns by kCreaseTurn.
    // Toward `outward` (-1 before the run, +1 after it) the search stops at fill beyond the end.
    auto crease = [&](std::size_t end, int outward) -> std::optional<std::size_t> {
        std::optional<std::size_t> best;
        double sharpest = kCreaseTurn;
        for (int dir : {-1, 1}) {
            double done = 0;
            for (std::size_t i = end, k = 0; k < m && done <= kCreaseReach; ++k) {
                if (filled(i) && dir == outward && i != end) break;
                if (double turn = filled(i) ? 0 : concaveTurn(i); turn > sharpest) sharpest = turn, best = i;
                const std::size_t j = next(i, dir);
                done += gapAt(dir > 0 ? i : j), i = j;
            }
        }
        return best;
    };
    // Gaps between runs closed first: a short one (a stray label), and one no crease bounds on
    // either side (skin the segmentation gave the other part: the chest's side beside a free arm).
    for (std::size_t i = 0; i < m; ++i) {
        if (kept[i] || !kept[next(i, -1)]) continue; // not a gap's first point
        std::size_t j = i;
        double length = gapAt(next(i, -1));
        while (!kept[j]) length += gapAt(j), j = next(j, 1);
        const bool uncreased = length <= kUncreasedGap && !crease(next(i, -1), 1) && !crease(j, -1);
        if (length < kMergedGap || uncreased)
            for (std::size_t g = i; g != j; g = next(g, 1)) kept[g] = true;
    }
    if (std::find(kept.begin(), kept.end(), false) == kept.end()) return kept; // one run round the loop
    std::vector<bool> moved(m, false);
    for (std::size_t start = 0; start < m; ++start) {
        if (!kept[start] || kept[next(start, -1)]) continue;
        std::size_t end = start;
        double length = 0;
        while (kept[next(end, 1)]) length += gapAt(end), end = next(end, 1);
        std::size_t a = crease(start, -1).value_or(start), b = crease(end, 1).value_or(end);
        double snapped = 0;
        for (std::size_t i = a; i != b && snapped <= length + 3 * kCreaseReach; i = next(i, 1)) snapped += gapAt(i);
        if (snapped > length + 2 * kCreaseReach + 1e-9) a = start, b = end; // the creases crossed over: keep the run
        for (double grown = 0; overFill && filled(next(a, -1)) && grown < kCreaseReach && next(a, -1) != b;)
            grown += gapAt(next(a, -1)), a = next(a, -1);
        for (double grown = 0; overFill && filled(next(b, 1)) && grown < kCreaseReach && next(b, 1) != a;)
            grown += gapAt(b), b = next(b, 1);
        for (std::size_t i = a;; i = next(i, 1)) {
            moved[i] = true;
            if (i == b) break;
        }
    }
    return moved;
}

/// `kept` of every loop without the runs that have under kEvidentSkin of skin along them (a
/// crossing on an edge from fill to skin reads half measured), unless no other run is left. A web
/// takes the labels of the parts it joins, so the arm's own loop, capped with fill where the arm
/// nearly touches the chest, carries trunk labels on its cap; the cap is no trunk skin (measured:
/// trunk-labelled cap points 7 and 10 mm beyond the truth's trunk on either side of one subject).
std::vector<std::vector<bool>> withoutRunsOfFill(const std::vector<segment::SectionLoop>& loops,
                                                 std::vector<std::vector<bool>> kept) {
    std::vector<std::vector<bool>> dropped = kept;
    bool skinLeft = false;
    for (std::size_t l = 0; l < loops.size(); ++l) {
        const std::vector<float>& measured = loops[l].measured;
        const std::vector<segment::Vec2>& points = loops[l].points;
        const std::size_t m = kept[l].size();
        if (measured.empty()) {
            skinLeft = skinLeft || std::find(kept[l].begin(), kept[l].end(), true) != kept[l].end();
            continue;
        }
        // Walked from a point not kept, a closed loop's runs do not wrap past the start.
        std::size_t origin = 0;
        if (loops[l].closed)
            while (origin + 1 < m && kept[l][origin]) ++origin;
        for (std::size_t k = 0; k < m;) {
            if (!kept[l][(origin + k) % m]) {
                ++k;
                continue;
            }
            std::size_t end = k + 1;
            double skinLength = 0;
            for (; end < m && kept[l][(origin + end) % m]; ++end) {
                const std::size_t i = (origin + end - 1) % m, j = (origin + end) % m;
                if (measured[i] >= 0.5f && measured[j] >= 0.5f) skinLength += (points[j] - points[i]).norm();
            }
            const bool skin = skinLength >= kEvidentSkin;
            for (std::size_t i = k; i < end && !skin; ++i) dropped[l][(origin + i) % m] = false;
            skinLeft = skinLeft || skin;
            k = end;
        }
    }
    return skinLeft ? dropped : kept;
}

/// Single-linkage clusters at `gap` (hash grid with cells of `gap`).
std::vector<std::size_t> clusterLabels(const std::vector<Point>& pts, double gap) {
    std::vector<std::size_t> parent(pts.size());
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    auto find = [&](std::size_t v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    auto cell = [&](double c) { return static_cast<long long>(std::floor(c / gap)); };
    auto key = [](long long x, long long y, long long z) {
        auto u = [](long long c) { return static_cast<std::uint64_t>(c + (1LL << 20)) & 0x1FFFFFu; };
        return u(x) * (std::uint64_t{1} << 42) + u(y) * (std::uint64_t{1} << 21) + u(z);
    };
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
    for (std::size_t i = 0; i < pts.size(); ++i)
        grid[key(cell(pts[i][0]), cell(pts[i][1]), cell(pts[i][2]))].push_back(i);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        long long cx = cell(pts[i][0]), cy = cell(pts[i][1]), cz = cell(pts[i][2]);
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy)
                for (long long dz = -1; dz <= 1; ++dz) {
                    auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
                    if (it == grid.end()) continue;
                    for (std::size_t j : it->second)
                        if (j > i && norm(sub(pts[i], pts[j])) <= gap) parent[find(i)] = find(j);
                }
    }
    std::vector<std::size_t> labels(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) labels[i] = find(i);
    return labels;
}

/// How well an ellipse explains skin points: radial residuals (m, signed) and the widest angle
/// around its centre with no skin (radians).
struct EllipseFit {
    Ellipse ellipse;
    std::vector<double> residual;
    double rms = 0, radius = 0, widestGap = 0;
};

std::optional<EllipseFit> fitSkin(const std::vector<Point2>& skin) {
    std::optional<Ellipse> e = fitEllipse(skin);
    if (!e || e->a > 3 * e->b) return std::nullopt;
    EllipseFit f{*e, {}, 0, std::sqrt(e->a * e->b), 0};
    std::vector<double> angles;
    double squared = 0;
    for (const Point2& p : skin) {
        const Point2 on = e->alongRay(p);
        f.residual.push_back(std::hypot(p[0] - e->centre[0], p[1] - e->centre[1]) -
                             std::hypot(on[0] - e->centre[0], on[1] - e->centre[1]));
        squared += f.residual.back() * f.residual.back();
        angles.push_back(std::atan2(p[1] - e->centre[1], p[0] - e->centre[0]));
    }
    f.rms = std::sqrt(squared / skin.size());
    std::sort(angles.begin(), angles.end());
    f.widestGap = angles.front() + 2 * M_PI - angles.back();
    for (std::size_t i = 1; i < angles.size(); ++i) f.widestGap = std::max(f.widestGap, angles[i] - angles[i - 1]);
    return f;
}

/// The fit again without the skin it does not explain: skin beyond 2.5 RMS residuals set aside
/// and the rest fitted again, until nothing more is set aside (a web pulls the first fit toward
/// itself). nullopt when under 12 points remain or a fit fails.
std::optional<EllipseFit> trimmedFit(const EllipseFit& first, const std::vector<Point2>& skin, std::size_t& kept) {
    std::vector<Point2> inliers = skin;
    EllipseFit fit = first;
    for (int round = 0; round < 8; ++round) {
        const double limit = std::max(2.5 * fit.rms, 0.01 * fit.radius);
        std::vector<Point2> within;
        for (std::size_t k = 0; k < inliers.size(); ++k)
            if (std::abs(fit.residual[k]) <= limit) within.push_back(inliers[k]);
        if (within.size() == inliers.size()) break;
        if (within.size() < 12) return std::nullopt;
        std::optional<EllipseFit> again = fitSkin(within);
        if (!again) return std::nullopt;
        inliers.swap(within), fit = *again;
    }
    kept = inliers.size();
    return fit;
}

/// The skin of an ordered section that lies off `fit`'s oval (more than 15% of its radius and three
/// RMS residuals: the trunk's skin across a web lay 23-44% of the radius off on four virtual scans,
/// an arm's own skin beyond a little fill beside the armpit up to 12%) and that fill parts from
/// the skin the oval explains: walking along the section
/// from it, fill comes before explained skin on one side and explained skin does not come without
/// fill on the other (a jump of four median steps, a run's end, stops a walk). That is skin
/// reached across a web (the trunk's, beyond the fill of a narrow gap); skin off the oval next to
/// skin on it is the limb's own (beside an armpit's crease) and stays.
std::vector<bool> skinAcrossFill(const std::vector<Point2>& q, const std::vector<double>& measured,
                                 const EllipseFit& fit) {
    const std::size_t n = q.size();
    std::vector<bool> off(n, false), across(n, false);
    std::vector<double> step(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Point2& b = q[(i + 1) % n];
        step[i] = std::hypot(b[0] - q[i][0], b[1] - q[i][1]);
        if (measured[i] < 0.5) continue;
        const Point2 on = fit.ellipse.alongRay(q[i]);
        off[i] = std::hypot(on[0] - q[i][0], on[1] - q[i][1]) > std::max(0.15 * fit.radius, 3 * fit.rms);
    }
    std::vector<double> sorted = step;
    std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
    const double jump = 4 * sorted[n / 2];
    enum class Side { None, Across, Beside };
    auto walk = [&](std::size_t i, bool forward) {
        bool fill = false;
        for (std::size_t k = 1; k < n; ++k) {
            const std::size_t from = forward ? (i + k - 1) % n : (i + n - k + 1) % n;
            const std::size_t j = forward ? (i + k) % n : (i + n - k) % n;
            if (step[forward ? from : j] > jump) return Side::None;
            if (measured[j] < 0.5)
                fill = true;
            else if (!off[j])
                return fill ? Side::Across : Side::Beside;
        }
        return Side::None;
    };
    for (std::size_t i = 0; i < n; ++i) {
        if (!off[i]) continue;
        const Side ahead = walk(i, true), behind = walk(i, false);
        across[i] =
            (ahead == Side::Across || behind == Side::Across) && ahead != Side::Beside && behind != Side::Beside;
    }
    return across;
}

/// Where the measured skin of a section fits an ellipse, moves each filled point onto it along
/// the ray from its centre; returns the largest move (0 when nothing moved). The fit is trusted
/// only when it explains the skin: radial RMS residual under 5% of the mean radius, axis ratio
/// under 3, and skin on every side of the centre (no angular gap over 150 degrees), so a loop
/// that is mostly fill, or a part that is no limb-like oval, keeps the remesh's fill (nullopt).
/// Skin reached across fill (skinAcrossFill of the fit trimmed of the skin it does not explain,
/// trimmedFit, when that keeps 80% of the skin and explains it within 2% of the radius) goes onto
/// the trimmed oval with the fill: a web across a narrow gap lies within the remesh's `measured`
/// distance of the scan, and so does the trunk's skin beyond it. (Moving all skin off the trimmed
/// oval also moved the armpit's own skin beside a crease: on the Poisson route 7 of 30 arm girths
/// fell by 1.6-7.8 mm.)
std::optional<double> refitFilledArcs(std::vector<Point2>& q, const std::vector<double>& measured) {
    std::vector<Point2> skin;
    for (std::size_t i = 0; i < q.size(); ++i)
        if (measured[i] >= 0.5) skin.push_back(q[i]);
    if (skin.size() == q.size()) return 0;
    if (skin.size() < 12) return std::nullopt;
    constexpr double sideless = 150 * M_PI / 180;
    const std::optional<EllipseFit> first = fitSkin(skin);
    if (!first) return std::nullopt;
    const bool firstTrusted = first->rms <= 0.05 * first->radius && first->widestGap <= sideless;
    std::size_t kept = 0;
    std::optional<EllipseFit> trimmed = trimmedFit(*first, skin, kept);
    if (trimmed && (kept < 0.8 * skin.size() || trimmed->rms > 0.02 * trimmed->radius || trimmed->widestGap > sideless))
        trimmed.reset();
    const std::vector<bool> across = trimmed ? skinAcrossFill(q, measured, *trimmed) : std::vector<bool>(q.size());
    const bool reached = std::find(across.begin(), across.end(), true) != across.end();
    const EllipseFit* fit = trimmed && (reached || !firstTrusted) ? &*trimmed : firstTrusted ? &*first : nullptr;
    if (!fit) return std::nullopt;
    double shift = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
        if (measured[i] >= 0.5 && !across[i]) continue;
        const Point2 on = fit->ellipse.alongRay(q[i]);
        shift = std::max(shift, std::hypot(on[0] - q[i][0], on[1] - q[i][1]));
        q[i] = on;
    }
    return shift;
}

bool resolve(const PointSpec& spec, const std::map<std::string, Point>& lm, Point& out, std::vector<std::string>& used,
             std::string& reason) {
    auto get = [&](const std::string& name, Point& p) {
        auto it = lm.find(name);
        if (it == lm.end()) {
            if (reason.empty()) reason = "landmark '" + name + "' not provided";
            return false;
        }
        if (std::find(used.begin(), used.end(), name) == used.end()) used.push_back(name);
        p = it->second;
        return true;
    };
    Point a{}, b{};
    if (!get(spec.a, a)) return false;
    if (spec.b.empty()) return out = a, true;
    if (!get(spec.b, b)) return false;
    out = add(a, scale(sub(b, a), spec.t));
    return true;
}

Point axisOf(const std::string& name, const BodyFrame& f) {
    return name == "ap" ? f.ap : name == "up" ? f.up : f.transverse;
}

double girthOf(const Section& s) { return s.girth; }

/// The geodesic path at -> via... -> to; a landmark the surface cannot reach is named in the reason.
Result surfaceLength(const Definition& d, const io::Mesh& mesh, const std::map<std::string, Point>& lm,
                     const GeodesicOptions& o, Result r) {
    std::vector<PointSpec> specs{d.at};
    specs.insert(specs.end(), d.via.begin(), d.via.end());
    specs.push_back(d.to);
    std::vector<Point> via(specs.size());
    std::vector<std::string> names;
    for (std::size_t i = 0; i < specs.size(); ++i) {
        if (!resolve(specs[i], lm, via[i], r.landmarksUsed, r.missingReason)) return r;
        names.push_back(specs[i].b.empty() ? specs[i].a : specs[i].a + "-" + specs[i].b);
    }
    SurfacePath path = geodesicPath(mesh, via, o, names);
    if (!path.error.empty()) {
        r.missingReason = path.error;
        return r;
    }
    r.value = path.length, r.geometry = std::move(path.points), r.bridgedLength = path.bridgedLength;
    return r;
}

} // namespace

double heightAboveFloor(const Point& p) { return p[2]; }
double distanceBetween(const Point& a, const Point& b) { return norm(sub(a, b)); }
double projectedBreadth(const Point& a, const Point& b, const Point& axis) {
    return std::abs(dot(sub(b, a), unit(axis)));
}

Point tiltedNormal(const Point& hinge, double degrees) {
    Point h = unit(Point{hinge[0], hinge[1], 0});
    double r = degrees * M_PI / 180;
    Point forward = cross(Point{0, 0, 1}, h); // in the floor, perpendicular to the hinge
    return add(scale(Point{0, 0, 1}, std::cos(r)), scale(forward, std::sin(r)));
}

namespace {

/// A mesh sliced across one normal, with the plane's axes (u, v, normal right-handed): a girth
/// search takes its sections along one normal from it, bucketing the triangles once.
struct PlaneSlicer {
    Point n, u, v;
    segment::MeshSlicer slicer;
    PlaneSlicer(const io::Mesh& mesh, const Point& normal)
        : n(unit(normal)), u(unit(cross(n, std::abs(n[2]) < 0.9 ? Point{0, 0, 1} : Point{1, 0, 0}))), v(cross(n, u)),
          slicer(mesh, toVec(n), toVec(u), toVec(v)) {}
    Point at(const segment::Vec2& uv, double height) const { return fromVec(slicer.point(uv, height)); }
};

/// The section of the `kept` points of `loops` at `plane` (each run's ends at its creases when
/// `parts` is not empty), its fill refitted when `refitFill`. nullopt when fewer than 3 points or
/// hull corners remain, or when `refitFill` and the ellipse refit is not trusted.
std::optional<Section> sectionOfKept(const PlaneSlicer& cut, const std::vector<segment::SectionLoop>& loops,
                                     const SectionPlane& plane, const std::vector<int>& parts,
                                     std::vector<std::vector<bool>> kept, bool refitFill) {
    const double height = dot(plane.point, cut.n);
    Section s;
    std::vector<double> measured;
    for (std::size_t l = 0; l < loops.size(); ++l) {
        const segment::SectionLoop& loop = loops[l];
        if (loop.closed && !parts.empty()) kept[l] = endsAtCreases(loop.points, loop.measured, kept[l], refitFill);
    }
    // A refitted limb's fill goes onto its oval, runs of it too (dropping them cost three arm girths
    // on the remesh.vdb cohort up to 3.5 mm).
    if (!parts.empty() && !refitFill) kept = withoutRunsOfFill(loops, std::move(kept));
    for (std::size_t l = 0; l < loops.size(); ++l) {
        const segment::SectionLoop& loop = loops[l];
        const std::size_t m = loop.points.size();
        for (std::size_t i = 0; i < m; ++i) {
            if (!kept[l][i]) continue;
            s.loop.push_back(cut.at(loop.points[i], height));
            measured.push_back(loop.measured.empty() ? 1.0 : loop.measured[i]);
            const std::size_t j = (i + 1) % m;
            if (loop.measured.empty() || !kept[l][j] || (j == 0 && !loop.closed)) continue;
            s.filledLength += bridgedLengthOf({s.loop.back(), cut.at(loop.points[j], height)},
                                              {loop.measured[i], loop.measured[j]}, {false});
        }
    }
    if (s.loop.size() < 3) return std::nullopt;
    const Point &u = cut.u, &v = cut.v;
    std::vector<Point2> q(s.loop.size());
    for (std::size_t i = 0; i < q.size(); ++i)
        q[i] = {dot(sub(s.loop[i], plane.point), u), dot(sub(s.loop[i], plane.point), v)};
    if (refitFill && s.filledLength > 0) {
        std::optional<double> shift = refitFilledArcs(q, measured);
        if (!shift) return std::nullopt;
        s.refitShift = *shift;
        for (std::size_t i = 0; i < q.size(); ++i)
            s.loop[i] = add(plane.point, add(scale(u, q[i][0]), scale(v, q[i][1])));
    }
    std::vector<std::size_t> hull = geometry::convexHullIndices(q);
    if (hull.size() < 3) return std::nullopt;
    for (std::size_t k = 0; k < hull.size(); ++k) {
        const Point& a = s.loop[hull[k]];
        const Point& b = s.loop[hull[(k + 1) % hull.size()]];
        s.hull.push_back(a);
        s.girth += norm(sub(b, a));
        s.largestGap = std::max(s.largestGap, norm(sub(b, a)));
    }
    return s;
}

/// sectionThrough on a mesh already sliced across the plane's normal.
std::optional<Section> sectionOn(const PlaneSlicer& cut, const Point& point, const std::vector<int>& parts,
                                 bool allClusters, double gap, HoleModel holes) {
    const double height = dot(point, cut.n);
    const std::vector<segment::SectionLoop> loops = cut.slicer.section(height);
    // The crossings that carry one of `parts` (their edge's nearer end's label), with their loop
    // and place in it.
    struct At {
        std::size_t loop, index;
    };
    std::vector<At> at;
    std::vector<Point> pts;
    for (std::size_t l = 0; l < loops.size(); ++l)
        for (std::size_t i = 0; i < loops[l].points.size(); ++i) {
            const std::vector<std::int32_t>& labels = loops[l].labels;
            if (!parts.empty() && !labels.empty() && std::find(parts.begin(), parts.end(), labels[i]) == parts.end())
                continue;
            at.push_back({l, i});
            pts.push_back(cut.at(loops[l].points[i], height));
        }
    if (pts.size() < 3) return std::nullopt;
    std::vector<std::vector<bool>> kept(loops.size());
    for (std::size_t l = 0; l < loops.size(); ++l) kept[l].assign(loops[l].points.size(), false);
    std::vector<std::size_t> labels = clusterLabels(pts, gap);
    std::size_t nearest = 0;
    double best = INFINITY;
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (double d = norm(sub(pts[i], point)); d < best) best = d, nearest = labels[i];
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (allClusters || labels[i] == nearest) kept[at[i].loop][at[i].index] = true;
    // A limb's run takes the fill beyond its ends (a crease the scanner did not see into, or a
    // bridge to another part) when the ellipse refit then puts that fill on the limb's own oval;
    // where the refit is not trusted, the run ends where its labels or creases end it.
    const bool refit = holes == HoleModel::Ellipse && !allClusters;
    const SectionPlane plane{point, cut.n};
    if (std::optional<Section> s = sectionOfKept(cut, loops, plane, parts, kept, refit)) return s;
    return refit ? sectionOfKept(cut, loops, plane, parts, kept, false) : std::nullopt;
}

} // namespace

std::optional<Section> sectionThrough(const io::Mesh& mesh, const SectionPlane& plane, const std::vector<int>& parts,
                                      bool allClusters, double gap, HoleModel holes) {
    return sectionOn(PlaneSlicer(mesh, plane.normal), plane.point, parts, allClusters, gap, holes);
}

Point2 Ellipse::alongRay(const Point2& p) const {
    double dx = p[0] - centre[0], dy = p[1] - centre[1];
    double c = std::cos(angle), sn = std::sin(angle);
    double x = c * dx + sn * dy, y = -sn * dx + c * dy; // in the ellipse's own axes
    double t = 1 / std::sqrt(x * x / (a * a) + y * y / (b * b));
    return {centre[0] + t * dx, centre[1] + t * dy};
}

// Written here: Eigen, CGAL and OpenVDB have no conic fit (CGAL's Min_ellipse_2 encloses points,
// it does not fit them).
std::optional<Ellipse> fitEllipse(const std::vector<Point2>& points) {
    if (points.size() < 6) return std::nullopt;
    // Centre and scale to unit RMS radius first: the scatter matrices are then well conditioned.
    Point2 mean{0, 0};
    for (const Point2& p : points) mean[0] += p[0] / points.size(), mean[1] += p[1] / points.size();
    double spread = 0;
    for (const Point2& p : points)
        spread += (std::pow(p[0] - mean[0], 2) + std::pow(p[1] - mean[1], 2)) / points.size();
    spread = std::sqrt(spread);
    if (!(spread > 0)) return std::nullopt;
    Eigen::MatrixXd quadratic(points.size(), 3), linear(points.size(), 3);
    for (std::size_t i = 0; i < points.size(); ++i) {
        double x = (points[i][0] - mean[0]) / spread, y = (points[i][1] - mean[1]) / spread;
        quadratic.row(i) << x * x, x * y, y * y;
        linear.row(i) << x, y, 1;
    }
    Eigen::Matrix3d s1 = quadratic.transpose() * quadratic, s2 = quadratic.transpose() * linear,
                    s3 = linear.transpose() * linear;
    Eigen::FullPivLU<Eigen::Matrix3d> s3lu(s3);
    if (!s3lu.isInvertible()) return std::nullopt;
    Eigen::Matrix3d t = -s3lu.solve(s2.transpose());
    Eigen::Matrix3d m = s1 + s2 * t;
    Eigen::Matrix3d reduced; // inverse of the constraint matrix 4ac - b^2 applied to m
    reduced.row(0) = m.row(2) / 2, reduced.row(1) = -m.row(1), reduced.row(2) = m.row(0) / 2;
    Eigen::EigenSolver<Eigen::Matrix3d> eig(reduced);
    if (eig.info() != Eigen::Success) return std::nullopt;
    for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d a1 = eig.eigenvectors().col(k).real();
        if (4 * a1[0] * a1[2] - a1[1] * a1[1] <= 0) continue; // the one ellipse solution
        Eigen::Vector3d a2 = t * a1;
        double A = a1[0], B = a1[1], C = a1[2], D = a2[0], E = a2[1], F = a2[2];
        Eigen::Matrix2d form;
        form << A, B / 2, B / 2, C;
        Eigen::Vector2d centre = form.ldlt().solve(Eigen::Vector2d(-D / 2, -E / 2));
        double atCentre = A * centre[0] * centre[0] + B * centre[0] * centre[1] + C * centre[1] * centre[1] +
                          D * centre[0] + E * centre[1] + F;
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> axes(form);
        Eigen::Vector2d lambda = axes.eigenvalues();
        double r0 = -atCentre / lambda[0], r1 = -atCentre / lambda[1]; // squared semi-axes
        if (!(r0 > 0) || !(r1 > 0)) return std::nullopt;
        int longAxis = r0 >= r1 ? 0 : 1;
        Ellipse e;
        e.centre = {mean[0] + spread * centre[0], mean[1] + spread * centre[1]};
        e.a = spread * std::sqrt(std::max(r0, r1)), e.b = spread * std::sqrt(std::min(r0, r1));
        e.angle = std::atan2(axes.eigenvectors()(1, longAxis), axes.eigenvectors()(0, longAxis));
        if (!std::isfinite(e.a) || !std::isfinite(e.b) || !std::isfinite(e.angle)) return std::nullopt;
        return e;
    }
    return std::nullopt;
}

double sectionExtent(const Section& section, const Point& axis) {
    Point a = unit(axis);
    double lo = INFINITY, hi = -INFINITY;
    for (const Point& p : section.hull) lo = std::min(lo, dot(p, a)), hi = std::max(hi, dot(p, a));
    return section.hull.empty() ? 0 : hi - lo;
}

BodyFrame bodyFrame(const std::map<std::string, Point>& lm) {
    BodyFrame f;
    auto l = lm.find("acromion_l"), r = lm.find("acromion_r");
    if (l == lm.end() || r == lm.end()) return f;
    Point t = sub(l->second, r->second);
    t[2] = 0;
    if (norm(t) < 0.05) return f; // too close to give a direction
    f.transverse = unit(t);
    f.ap = cross(f.up, f.transverse);
    return f;
}

Result measure(const Definition& d, const io::Mesh& mesh, const std::map<std::string, Point>& lm,
               const BodyFrame& frame, const GeodesicOptions& geodesic, HoleModel holes, const PlaneTilt& tilt) {
    Result r;
    r.id = d.id;
    r.value = NAN;
    if (d.kind == Kind::SurfaceLength) return surfaceLength(d, mesh, lm, geodesic, std::move(r));
    Point at{}, to{};
    if (!resolve(d.at, lm, at, r.landmarksUsed, r.missingReason)) return r;
    bool needsTo =
        d.kind == Kind::Distance || d.kind == Kind::Breadth || d.kind == Kind::MinGirth || d.kind == Kind::MaxGirth;
    if (needsTo && !resolve(d.to, lm, to, r.landmarksUsed, r.missingReason)) return r;
    Point normal = frame.up;
    if (d.normal == "line") {
        Point a{}, b{};
        if (!resolve({d.line[0]}, lm, a, r.landmarksUsed, r.missingReason) ||
            !resolve({d.line[1]}, lm, b, r.landmarksUsed, r.missingReason))
            return r;
        normal = unit(sub(b, a));
    }
    // A normal leaning to the front lowers the plane's front: z falls as the AP coordinate grows.
    constexpr double kDegree = geometry::kPi / 180;
    if (tilt.front != 0)
        normal =
            unit(add(scale(normal, std::cos(tilt.front * kDegree)), scale(frame.ap, std::sin(tilt.front * kDegree))));
    if (tilt.side != 0)
        normal = unit(
            add(scale(normal, std::cos(tilt.side * kDegree)), scale(frame.transverse, std::sin(tilt.side * kDegree))));
    switch (d.kind) {
    case Kind::Height: r.value = heightAboveFloor(at), r.geometry = {at, {at[0], at[1], 0}}; return r;
    case Kind::Distance: r.value = distanceBetween(at, to), r.geometry = {at, to}; return r;
    case Kind::Breadth: r.value = projectedBreadth(at, to, axisOf(d.axis, frame)), r.geometry = {at, to}; return r;
    default: break;
    }
    std::optional<Section> best;
    int steps = d.kind == Kind::MinGirth || d.kind == Kind::MaxGirth ? std::max(2, d.searchSteps) : 1;
    const PlaneSlicer cut(mesh, normal);
    for (int i = 0; i < steps; ++i) {
        Point p = steps == 1 ? at : add(at, scale(sub(to, at), double(i) / (steps - 1)));
        std::optional<Section> s = sectionOn(cut, p, d.parts, d.allClusters, 0.02, holes);
        if (!s) continue;
        bool better = !best || (d.kind == Kind::MinGirth ? s->girth < best->girth : s->girth > best->girth);
        if (better) best = std::move(s);
    }
    if (!best) {
        r.missingReason = "the section plane misses the body part at the landmark";
        return r;
    }
    r.value = d.kind == Kind::SectionBreadth ? sectionExtent(*best, axisOf(d.axis, frame)) : girthOf(*best);
    r.geometry = best->hull;
    r.bridgedGap = best->largestGap;
    r.bridgedLength = best->filledLength;
    r.refitShift = best->refitShift;
    return r;
}

const std::vector<Definition>& table1Definitions() {
    // Labels: 1 head (with neck), 2 trunk, 4 right arm, 6 right leg (hw::BodyPart).
    const std::vector<int> head{1}, trunk{2}, arm{4}, leg{6}, hips{2, 5, 6};
    auto girth = [](std::string id, std::string t1, PointSpec at, std::vector<int> parts, double err) {
        Definition d;
        d.id = std::move(id), d.table1 = std::move(t1), d.kind = Kind::Girth, d.group = "circumference",
        d.at = std::move(at);
        d.normal = "floor", d.parts = std::move(parts), d.allowableError = err;
        return d;
    };
    auto along = [](Definition d, std::string a, std::string b) {
        d.normal = "line", d.line = {std::move(a), std::move(b)};
        return d;
    };
    auto search = [](Definition d, Kind k, PointSpec to, int steps) {
        d.kind = k, d.to = std::move(to), d.searchSteps = steps;
        return d;
    };
    auto length = [](std::string id, std::string t1, Kind k, PointSpec a, PointSpec b) {
        Definition d;
        d.id = std::move(id), d.table1 = std::move(t1), d.kind = k, d.group = "length", d.at = std::move(a),
        d.to = std::move(b);
        d.allowableError = k == Kind::Height ? 0.004 : 0.005;
        return d;
    };
    auto width = [](std::string id, std::string t1, Kind k, PointSpec a, PointSpec b, std::string axis,
                    std::vector<int> parts, double err) {
        Definition d;
        d.id = std::move(id), d.table1 = std::move(t1), d.kind = k, d.group = "width", d.at = std::move(a),
        d.to = std::move(b);
        d.axis = std::move(axis), d.normal = "floor";
        d.parts = std::move(parts), d.allowableError = err;
        return d;
    };
    static const std::vector<Definition> list = [&] {
        PointSpec chest{"nipple_l", "nipple_r", 0.5};
        std::vector<Definition> v;
        // The trunk is one part at any level, so its sections keep every trunk cluster: where the arms join
        // (the chest level can lie above the axillae) the sides carry arm labels and split the loop into
        // front and back; a tape still spans both (measured: 785 mm for one half vs 948 mm, the body's
        // 947 mm chest, on female-average arms-relaxed).
        auto wholeTrunk = [](Definition d) {
            d.allClusters = true;
            return d;
        };
        v.push_back(girth("head_girth", "Head", {"glabella"}, head, 0.004));
        v.push_back(girth("neck_girth", "Neck", {"cervicale", "vertex", 0.12}, head, 0.004));
        v.push_back(along(girth("arm_girth_relaxed", "Arm (relaxed)", {"acromion_r", "elbow_r", 0.5}, arm, 0.004),
                          "acromion_r", "elbow_r"));
        v.push_back(along(search(girth("forearm_girth", "Forearm", {"elbow_r", "wrist_r", 0.1}, arm, 0.004),
                                 Kind::MaxGirth, {"elbow_r", "wrist_r", 0.5}, 9),
                          "elbow_r", "wrist_r"));
        v.push_back(along(girth("wrist_girth", "Wrist", {"wrist_r"}, arm, 0.004), "elbow_r", "wrist_r"));
        v.push_back(wholeTrunk(girth("chest_girth", "Chest", chest, trunk, 0.009)));
        v.push_back(wholeTrunk(girth("waist_girth", "Waist", {"navel"}, trunk, 0.009)));
        Definition hip = search(girth("hip_girth", "Gluteal (hip)", {"crotch", "navel", 0.0}, hips, 0.009),
                                Kind::MaxGirth, {"crotch", "navel", 0.6}, 13);
        hip.allClusters = true;
        v.push_back(hip);
        v.push_back(girth("mid_thigh_girth", "Mid-thigh", {"trochanterion_r", "knee_r", 0.5}, leg, 0.004));
        v.push_back(search(girth("calf_girth", "Calf", {"knee_r", "ankle_r", 0.2}, leg, 0.004), Kind::MaxGirth,
                           {"knee_r", "ankle_r", 0.6}, 13));
        v.push_back(search(girth("ankle_girth", "Ankle", {"ankle_r", "knee_r", 0.05}, leg, 0.004), Kind::MinGirth,
                           {"ankle_r", "knee_r", 0.35}, 11));
        v.push_back(length("acromion_radiale_length", "Shoulder-Elbow", Kind::Distance, {"acromion_r"}, {"elbow_r"}));
        v.push_back(length("radiale_stylion_length", "Radiale-stylion", Kind::Distance, {"elbow_r"}, {"wrist_r"}));
        v.push_back(length("midstylion_dactylion_length", "Midstylion-dactylion", Kind::Distance, {"wrist_r"},
                           {"dactylion_r"}));
        v.push_back(length("iliospinale_height", "Iliospinale to floor", Kind::Height, {"iliospinale_r"}, {}));
        v.push_back(length("trochanterion_height", "Trochanterion", Kind::Height, {"trochanterion_r"}, {}));
        v.push_back(length("trochanterion_tibiale_length", "Trochanterion-tibiale laterale", Kind::Distance,
                           {"trochanterion_r"}, {"knee_r"}));
        v.push_back(length("tibiale_height", "Tibiale laterale", Kind::Height, {"knee_r"}, {}));
        v.push_back(
            length("tibiale_sphyrion_length", "Tibiale-sphyrion tibiale", Kind::Distance, {"knee_r"}, {"ankle_r"}));
        v.push_back(length("foot_length", "Foot", Kind::Distance, {"pternion_r"}, {"akropodion_r"}));
        v.push_back(width("biacromial_breadth", "Bi-acromial", Kind::Breadth, {"acromion_l"}, {"acromion_r"},
                          "transverse", {}, 0.004));
        v.push_back(width("biiliocristal_breadth", "Bi-iliocrestal", Kind::Breadth, {"iliocristale_l"},
                          {"iliocristale_r"}, "transverse", {}, 0.004));
        v.push_back(wholeTrunk(
            width("chest_breadth", "Chest (transverse)", Kind::SectionBreadth, chest, {}, "transverse", trunk, 0.004)));
        v.push_back(
            wholeTrunk(width("chest_depth", "Chest (A-P)", Kind::SectionBreadth, chest, {}, "ap", trunk, 0.005)));
        Definition humerus = width("humerus_breadth", "Bi-epicondylar (humerus)", Kind::SectionBreadth, {"elbow_r"}, {},
                                   "transverse", arm, 0.004);
        v.push_back(along(humerus, "acromion_r", "elbow_r"));
        v.push_back(along(width("wrist_breadth", "Wrist", Kind::SectionBreadth, {"wrist_r"}, {}, "ap", arm, 0.004),
                          "elbow_r", "wrist_r"));
        v.push_back(width("knee_breadth", "Knee", Kind::SectionBreadth, {"knee_r"}, {}, "transverse", leg, 0.004));
        v.push_back(width("bimalleolar_breadth", "Bi-malleolar", Kind::SectionBreadth, {"ankle_r"}, {}, "transverse",
                          leg, 0.004));
        return v;
    }();
    return list;
}

const std::vector<Definition>& surfaceLengthDefinitions() {
    auto path = [](std::string id, std::string name, std::string from, std::vector<PointSpec> via, std::string to) {
        Definition d;
        d.id = std::move(id), d.table1 = std::move(name), d.kind = Kind::SurfaceLength, d.group = "surface length";
        d.at = {std::move(from)}, d.via = std::move(via), d.to = {std::move(to)};
        d.allowableError = 0.005; // ISO 20685-1: segment lengths
        return d;
    };
    static const std::vector<Definition> list{
        // ISO 8559-1 arm length: from the acromion over the elbow to the wrist, along the skin.
        path("arm_length_surface", "Arm length over the elbow (surface)", "acromion_r", {{"elbow_r"}}, "wrist_r"),
        // ISO 8559-1 bust point to bust point, along the skin (a tape laid on the chest).
        path("bust_point_to_bust_point_surface", "Bust point to bust point (surface)", "nipple_r", {}, "nipple_l"),
        // Across the back over the cervicale, acromion to acromion (the back shoulder line).
        path("shoulder_back_surface", "Acromion-cervicale-acromion across the back (surface)", "acromion_r",
             {{"cervicale"}}, "acromion_l"),
        // The front rise: navel down the belly to the crotch, which lies in a scanner hole on raw scans.
        path("front_rise_surface", "Navel to crotch over the front (surface)", "navel", {}, "crotch"),
    };
    return list;
}

} // namespace soma::measure
