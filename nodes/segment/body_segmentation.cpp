#include "nodes/segment/body_segmentation.h"
#include "geometry/constants.h"
#include "io/mesh_scalars.h"
#include "geometry/mesh_geometry.h"
#include "geometry/mesh_topology.h"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

namespace soma::segment {

std::vector<double> labelAgreement(const std::vector<std::int32_t>& truth, const std::vector<std::int32_t>& labels) {
    std::vector<double> total(7, 0), right(7, 0), out(7, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < truth.size() && i < labels.size(); ++i)
        if (truth[i] >= 0 && truth[i] < 7) total[truth[i]] += 1, right[truth[i]] += labels[i] == truth[i];
    for (int p = 0; p < 7; ++p)
        if (total[p] > 0) out[p] = right[p] / total[p];
    return out;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Vec3 kUp(0, 0, 1);

/// The trunk's limit on one side of one section: how far from the midline the trunk reaches,
/// and whether an arm lies beyond it there.
struct SideLimit {
    double edge = kNaN; ///< m from the midline
    bool arm = false;
    bool valley = false; ///< the arm touches: the limit is a valley of the thickness profile, not a gap
};

/// Sections where a limb is fused to the trunk's loop: the trunk's outline there is interpolated
/// between the sections just below (`below`) and above (`above`) the span; -1 outside spans.
struct FusedSpan {
    int below = -1, above = -1;
};

// Where an arm lies against the trunk the scanner sees the trunk's side wall but not the arm's
// inner face, so the crease is a hole, and a remesh's fill there (`measured` 0) follows neither
// surface: on validation scans it ran the crease about 6 mm beyond the trunk wall the scan saw.
// The trunk's measured skin on this side of the section, as a distance from the midline, up to
// `edge`: a valley limit on fill moves in to it, and the fill beyond joins the arm whose unseen
// inner face it stands for. NaN when the mesh has no `measured` scalar.
double measuredTrunkReach(const std::vector<SectionLoop>& loops, double midline, int side, double edge) {
    double reach = kNaN;
    for (const SectionLoop& loop : loops) {
        if (loop.measured.size() != loop.points.size()) return kNaN;
        for (std::size_t i = 0; i < loop.points.size(); ++i) {
            double d = side * (loop.points[i].x() - midline);
            if (d >= 0 && d <= edge && loop.measured[i] >= 0.5 && !(d <= reach)) reach = d;
        }
    }
    return reach;
}

// Spans where a per-section extent `out` (NaN: none) jumps out by more than `jump` over the
// last section of its own and comes back within `maxSpan` sections: (the section below the span,
// the first one above it). Sections [from, to).
std::vector<std::pair<int, int>> jumpSpans(const std::vector<double>& out, int from, int to, double jump, int maxSpan) {
    std::vector<std::pair<int, int>> spans;
    int before = -1; // the last section with an extent of its own
    for (int k = from; k < to; ++k) {
        if (std::isnan(out[std::size_t(k)])) continue;
        auto own = [&](int j) { return !std::isnan(out[std::size_t(j)]) && out[std::size_t(j)] <= out[std::size_t(before)] + jump; };
        if (before < 0 || own(k)) {
            before = k;
            continue;
        }
        int after = k + 1;
        while (after < to && after - before <= maxSpan && !own(after)) ++after;
        if (after >= to || after - before > maxSpan) {
            before = k; // a real widening, or one that runs on to the end
            continue;
        }
        spans.emplace_back(before, after);
        k = after - 1;
    }
    return spans;
}

double segmentDistanceSquared(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (a + t * ab - p).squaredNorm();
}

/// Distance from p to a closed polygon's outline, negative inside.
double signedDistance(const SectionLoop& loop, const Vec2& p) {
    double best = 1e300;
    for (std::size_t a = 0, m = loop.points.size(); a < m; ++a) best = std::min(best, segmentDistanceSquared(p, loop.points[a], loop.points[(a + 1) % m]));
    return loop.contains(p) ? -std::sqrt(best) : std::sqrt(best);
}

class Segmenter {
public:
    Segmenter(const io::Mesh& mesh, const SegmentationOptions& options)
        : mesh_(mesh), step_(options.step), floor_(options.floorHeight), progress_(options.progress) {}
    BodySegmentation run();

private:
    void checkShape();
    double statureAbove(double zTop);
    void findHorizontalFrame();
    void sliceBody();
    void findCrotch();
    void findNeck();
    void findTrunkLoops();
    void findLateralLimits();
    void bridgeFusedSpans();
    bool outsideFusedOutline(const Vec3& p) const;
    void findShoulders();
    void labelVertices();
    void growPelvis();
    void assignLooseFragments(const geometry::VertexAdjacency& adj);
    void sideLegsBySection();
    void fitTrunkAxis();
    void buildStickFigure();
    void checkPlausibility();

    int sliceIndex(double z) const { return std::clamp(int(std::floor((z - z0_) / step_)), 0, int(slices_.size()) - 1); }
    double sliceHeight(int k) const { return z0_ + (k + 0.5) * step_; }
    double midline(double z) const; ///< u of the body midline at height z
    double legMidline() const { return (legLeft_.x() + legRight_.x()) / 2; } ///< u midway between the leg centres at the crotch
    SideLimit sideLimit(const std::vector<double>& trunk, const std::vector<double>& all, int centre, int side) const;
    void issue(std::string what) { out_.issues.push_back(std::move(what)); }
    void landmark(const std::string& name, const Vec3& p) { out_.landmarks.emplace_back(name, p); }
    Vec3 lowestHitAbove(const Vec2& uv, double zMin, double zMax) const;
    Vec3 crotchInHole(const Vec2& mid, int kJoined, const Vec3& joined) const;
    std::optional<std::size_t> nearestLoop(const Vec2& uv, int k) const;
    enum class On { Nothing, Trunk, Limb };
    On onWhat(const Vec2& uv, int k) const;
    bool onLimbLoop(const Vec2& uv, double z) const;

    void progress(double fraction, const char* next) const {
        if (progress_) progress_(fraction, next);
    }

    const io::Mesh& mesh_;
    double step_, floor_;
    std::function<void(double, const std::string&)> progress_;
    BodySegmentation out_;
    double z0_ = 0, height_ = 0;
    Vec3 anterior_, left_;
    std::unique_ptr<MeshSlicer> slicer_;
    std::vector<std::vector<SectionLoop>> slices_;
    Vec2 legLeft_, legRight_; ///< (u, v) leg centres at the crotch
    double planeSlack_ = 0;   ///< labelling slack at the limit planes: 0 when both come from valleys (see labelVertices)
    Vec3 crotch_;          ///< where the legs join (the trunk's start)
    Vec3 crotchBottom_;    ///< the crotch landmark: the top of the gap between the legs, at or below crotch_
    int kCrotch_ = 0, kNeck_ = 0, kNeckBase_ = 0;
    Vec2 neckCentre_;
    double neckU_ = 0;
    std::vector<SideLimit> limits_[2]; ///< per slice, [0] left, [1] right
    std::vector<FusedSpan> fused_; ///< per slice
    std::vector<int> trunkLoop_; ///< per slice from the crotch to the neck: the trunk's own loop (-1 elsewhere)
    int kAxilla_[2] = {-1, -1};
    double halfWidth_ = 0;
    Vec3 shoulder_[2], axilla_[2], armRoot_[2];
    std::vector<char> head_;
    double headBottom_ = 0;
    std::vector<float> geodesic_;
};

void Segmenter::checkShape() {
    if (mesh_.triangles.empty()) throw SegmentationError("segmentation needs a triangle mesh, got a point cloud");
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const auto& p : mesh_.positions) lo = lo.cwiseMin(toVec3(p)), hi = hi.cwiseMax(toVec3(p));
    z0_ = lo.z(), height_ = hi.z() - lo.z();
    double breadth = std::max(hi.x() - lo.x(), hi.y() - lo.y());
    if (height_ < 0.9)
        throw SegmentationError(fmt::format("vertical extent {:.2f} m is too small for a standing adult body "
                                            "(a lying subject, a partial scan, or wrong units or up axis?)", height_));
    if (height_ > 2.6) throw SegmentationError(fmt::format("vertical extent {:.2f} m is too tall for a body (wrong units?)", height_));
    if (breadth > 1.3 * height_)
        throw SegmentationError(fmt::format("the body is {:.2f} m wide but {:.2f} m tall: a lying subject or wrong up axis?", breadth, height_));
    out_.frame.stature = statureAbove(hi.z());
    if (std::size_t holes = geometry::countOpenEdges(geometry::countEdgeUses(mesh_.triangles)).boundary; holes > 0)
        issue(fmt::format("mesh is not watertight ({} boundary edges): sections and volumes near holes are unreliable", holes));
}

// The floor is the stature's origin when it is known and plausible: a floor the feet sink
// into, or one far below them, is a wrong input, not a reason to report a wrong stature.
double Segmenter::statureAbove(double zTop) {
    constexpr double kFloorReach = 0.03; // m: a remesh's bulge under the soles is about 1 cm
    if (std::isnan(floor_)) return zTop - z0_;
    if (std::abs(floor_ - z0_) > kFloorReach) {
        issue(fmt::format("floor at z = {:.3f} m is {:.0f} mm from the body's lowest point (within {:.0f} mm expected): "
                          "stature taken from the lowest point", floor_, 1000 * (floor_ - z0_), 1000 * kFloorReach));
        return zTop - z0_;
    }
    return zTop - floor_;
}

// Legs give the transverse direction (between the knees) and the feet the anterior one (toes
// point forward), so no assumption about the file's facing is needed.
void Segmenter::findHorizontalFrame() {
    MeshSlicer flat(mesh_, kUp, Vec3::UnitX(), Vec3::UnitY());
    std::vector<SectionLoop> knee = flat.section(z0_ + 0.27 * height_);
    knee.erase(std::remove_if(knee.begin(), knee.end(), [](const SectionLoop& l) { return !l.closed; }), knee.end());
    std::sort(knee.begin(), knee.end(), [](const SectionLoop& a, const SectionLoop& b) { return a.area() > b.area(); });
    if (knee.empty()) throw SegmentationError("no closed section at knee height: not a standing body");
    Vec2 c1, c2;
    if (knee.size() >= 2 && knee[1].area() > 0.35 * knee[0].area()) {
        c1 = knee[0].centroid(), c2 = knee[1].centroid();
    } else { // touching knees: one loop, split across its major axis
        Vec2 c = knee[0].centroid();
        Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
        for (const Vec2& p : knee[0].points) cov += (p - c) * (p - c).transpose();
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
        const auto sides = centroidsAcross(knee[0].points, c, eig.eigenvectors().col(1));
        if (!sides) throw SegmentationError("the section at knee height could not be split into two legs");
        c2 = sides->first, c1 = sides->second;
    }
    Vec2 lateral = (c2 - c1).normalized(), ap(-lateral.y(), lateral.x());
    // Area centroids of the sections through the feet and through the ankles.
    auto centroidAt = [&](double z) {
        Vec2 sum(0, 0);
        double area = 0;
        for (const auto& loop : flat.section(z))
            if (loop.closed) sum += loop.centroid() * loop.area(), area += loop.area();
        return area > 0 ? Vec2(sum / area) : Vec2(kNaN, kNaN);
    };
    double forward = (centroidAt(z0_ + 0.015 * height_) - centroidAt(z0_ + 0.07 * height_)).dot(ap);
    if (std::isnan(forward)) forward = 0;
    if (std::abs(forward) < 0.01) issue("front and back are undetermined: the feet do not point forward");
    if (forward < 0) ap = -ap;
    anterior_ = Vec3(ap.x(), ap.y(), 0);
    left_ = kUp.cross(anterior_);
    Vec3 p1(c1.x(), c1.y(), 0), p2(c2.x(), c2.y(), 0);
    Vec2 u1(p1.dot(left_), p1.dot(anterior_)), u2(p2.dot(left_), p2.dot(anterior_));
    legLeft_ = u1.x() > u2.x() ? u1 : u2;
    legRight_ = u1.x() > u2.x() ? u2 : u1;
}

void Segmenter::sliceBody() {
    slicer_ = std::make_unique<MeshSlicer>(mesh_, kUp, left_, anterior_);
    slices_.resize(std::size_t(std::max(1.0, std::floor(height_ / step_))));
    tbb::parallel_for(std::size_t(0), slices_.size(), [&](std::size_t k) { slices_[k] = slicer_->section(sliceHeight(int(k))); });
}

int loopContaining(const std::vector<SectionLoop>& loops, const Vec2& p) {
    for (std::size_t i = 0; i < loops.size(); ++i)
        if (loops[i].closed && loops[i].contains(p)) return int(i);
    return -1;
}

// Touching legs share one section loop: the leg centres move apart to the centroids of its two
// sides of the parting plane (where the legs parted while their loops were separate), their
// midpoint staying on that plane, which also gives the body's midline. Frozen where the loops
// merged, the centres stayed up to 12 mm medial on scans, whose remesh joins touching thighs
// lower than the source does, so the legs joined 11 mm high there.
std::pair<Vec2, Vec2> spreadOverJoinedLoop(const SectionLoop& joined, const Vec2& parting, const Vec2& left, const Vec2& right) {
    const auto sides = centroidsAcross(joined.points, parting, (left - right).normalized());
    if (!sides) return {left, right};
    const Vec2 half = (sides->first - sides->second) / 2;
    return {parting + half, parting - half};
}

// The thesis's refinement: move up from the knees until the AP thickness midway between the
// leg centres is no lower than at the centres themselves. Separate legs give no thickness
// midway; touching legs give a waist between two humps; both close at the crotch.
void Segmenter::findCrotch() {
    const Vec2 apDir(0, 1);
    Vec2 left = legLeft_, right = legRight_, parting = (left + right) / 2;
    for (int k = sliceIndex(z0_ + 0.27 * height_); k <= sliceIndex(z0_ + 0.65 * height_); ++k) {
        const auto& loops = slices_[k];
        int li = loopContaining(loops, left), ri = loopContaining(loops, right);
        if (li >= 0 && ri >= 0 && li != ri) left = loops[li].centroid(), right = loops[ri].centroid(), parting = (left + right) / 2;
        else if (li >= 0 && li == ri) std::tie(left, right) = spreadOverJoinedLoop(loops[li], parting, left, right);
        double tl = chordLength(loops, left, apDir), tr = chordLength(loops, right, apDir);
        Vec2 mid = (left + right) / 2, interval;
        double tm = chordLength(loops, mid, apDir, &interval);
        // The thickness midway is taken just beside the midline, on both sides: on the midline a
        // gluteal cleft shortens the chord on a source mesh, while a scan's remesh bridges it
        // (the scanner does not see into it), and the legs joined 13 mm lower on the scans
        // (docs/trunk_robustness.md; segment.body 18).
        const Vec2 beside(0.1 * (left.x() - right.x()), 0);
        double tBeside = std::min(chordLength(loops, mid + beside, apDir), chordLength(loops, mid - beside, apDir));
        if (tm > 0 && tBeside >= 0.98 * std::min(tl, tr)) {
            kCrotch_ = k;
            legLeft_ = left, legRight_ = right;
            Vec2 uv(mid.x(), mid.y() + (interval.x() + interval.y()) / 2);
            crotch_ = lowestHitAbove(uv, sliceHeight(k) - 4 * step_, sliceHeight(k) + step_);
            double ratio = (crotch_.z() - z0_) / height_;
            if (ratio < 0.3 || ratio > 0.62)
                throw SegmentationError(fmt::format("the legs join at {:.0f}% of the height, outside 30-62%: "
                                                    "not a whole standing body (partial scan or not a human?)", 100 * ratio));
            crotchBottom_ = crotchInHole(mid, k, crotch_);
            landmark("crotch", crotchBottom_);
            return;
        }
    }
    throw SegmentationError("no crotch found: two legs joining a trunk were not seen (partial scan or not a human?)");
}

// The crotch itself lies in the scanner's hole between the legs, below the level where the
// criterion above finds the legs joined (5-118 mm on the validation cohort; that level stays the
// trunk's start). On a remesh, going down the midline from there, the first section whose
// midline chord ends on fill (`measured` < 0.5) or misses the body, and goes on doing so for 1 cm
// (segment.body 10), is the top of that hole: the landmark goes there, at most 10% of the stature
// down. A mesh without the flag is all skin, so there the top of the gap between the legs is the
// first section whose chord misses the body (segment.body 13). Where there is no such section
// (touching thighs) or it starts at the joined level, the criterion's point stays.
Vec3 Segmenter::crotchInHole(const Vec2& mid, int kJoined, const Vec3& joined) const {
    const Vec2 apDir(0, 1);
    const int lowest = std::max(0, sliceIndex(sliceHeight(kJoined) - 0.1 * height_));
    // The hole must go on for 1 cm below its top: a sliver of fill in a crease above it (a few
    // vertices just beyond the support distance) is not the hole.
    const int run = 1 + int(std::ceil(0.01 / step_));
    int top = -1;
    std::optional<ChordEnds> topChord;
    for (int k = kJoined; k >= lowest; --k) {
        const std::optional<ChordEnds> chord = outerChord(slices_[std::size_t(k)], mid, apDir);
        if (chord && chord->measuredFirst >= 0.5f && chord->measuredLast >= 0.5f) {
            top = -1;
            continue;
        }
        if (top < 0) top = k, topChord = chord;
        if (top - k + 1 < run && k > lowest) continue;
        const Vec2 uv = topChord ? Vec2(mid.x(), mid.y() + (topChord->first + topChord->last) / 2) : mid;
        const Vec3 point = lowestHitAbove(uv, sliceHeight(top) - step_, sliceHeight(top) + step_);
        return point.z() < joined.z() ? point : joined;
    }
    return joined;
}

Vec3 Segmenter::lowestHitAbove(const Vec2& uv, double zMin, double zMax) const {
    Vec3 q = left_ * uv.x() + anterior_ * uv.y();
    double best = kNaN;
    for (const auto& f : mesh_.triangles) {
        Vec3 a = toVec3(mesh_.positions[f[0]]), b = toVec3(mesh_.positions[f[1]]), c = toVec3(mesh_.positions[f[2]]);
        double d = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
        if (std::abs(d) < 1e-16) continue;
        double wb = ((q.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (q.y() - a.y())) / d;
        double wc = ((b.x() - a.x()) * (q.y() - a.y()) - (q.x() - a.x()) * (b.y() - a.y())) / d;
        if (wb < 0 || wc < 0 || wb + wc > 1) continue;
        double z = a.z() + wb * (b.z() - a.z()) + wc * (c.z() - a.z());
        if (z >= zMin && z <= zMax && !(z >= best)) best = z;
    }
    if (std::isnan(best)) best = (zMin + zMax) / 2;
    return Vec3(q.x(), q.y(), best);
}

// The neck is the narrowest section on the way down from the head.
void Segmenter::findNeck() {
    int top = sliceIndex(z0_ + 0.97 * height_), bottom = sliceIndex(z0_ + 0.70 * height_);
    std::vector<double> perimeter(slices_.size(), kNaN);
    std::vector<Vec2> centre(slices_.size());
    Vec2 previous(kNaN, kNaN);
    for (int k = top; k >= bottom; --k) {
        const SectionLoop* chosen = nullptr;
        double best = 1e300;
        for (const auto& loop : slices_[k]) {
            if (!loop.closed) continue;
            double score = std::isnan(previous.x()) ? -loop.area() : (loop.centroid() - previous).norm();
            if (score < best) best = score, chosen = &loop;
        }
        if (!chosen) continue;
        previous = chosen->centroid();
        perimeter[k] = chosen->perimeter(), centre[k] = previous;
    }
    int kMin = -1;
    for (int k = sliceIndex(z0_ + 0.78 * height_); k <= sliceIndex(z0_ + 0.94 * height_); ++k)
        if (!std::isnan(perimeter[k]) && (kMin < 0 || perimeter[k] < perimeter[kMin])) kMin = k;
    if (kMin < 0) throw SegmentationError("no neck found: no section below the top of the head");
    kNeck_ = kMin, neckCentre_ = centre[kMin], neckU_ = centre[kMin].x();
    kNeckBase_ = -1;
    for (int k = kMin - 1; k >= bottom; --k)
        if (!std::isnan(perimeter[k]) && perimeter[k] > 1.4 * perimeter[kMin]) {
            kNeckBase_ = k + 1;
            break;
        }
    if (kNeckBase_ < 0) {
        issue("the neck does not widen into shoulders");
        kNeckBase_ = sliceIndex(z0_ + 0.8 * height_);
    }
    landmark("neck_base", slicer_->point(centre[kNeckBase_], sliceHeight(kNeckBase_)));
    // Head (with the neck, as hw::BodyPart has it): what lies above the neck base and is
    // connected to the top of the head; below the narrowest section only within the neck's
    // own width, so the slopes of the shoulders stay with the trunk.
    double neckHalf = 0;
    for (const auto& loop : slices_[kNeck_])
        if (loop.closed && loop.contains(neckCentre_))
            for (const Vec2& p : loop.points) neckHalf = std::max(neckHalf, std::abs(p.x() - neckCentre_.x()));
    if (neckHalf <= 0) neckHalf = 0.06;
    head_.assign(mesh_.positions.size(), 0);
    // Halfway up the neck from its base: below that the rig's clavicles and trapezius still
    // pull on the skin, as they do on a body.
    const double zBase = (sliceHeight(kNeckBase_) + sliceHeight(kNeck_)) / 2, zNeck = sliceHeight(kNeck_);
    auto inHead = [&](std::size_t i) {
        Vec3 p = toVec3(mesh_.positions[i]);
        if (p.z() < zBase) return false;
        return p.z() >= zNeck || std::abs(slicer_->project(p).x() - neckCentre_.x()) <= 1.3 * neckHalf;
    };
    std::size_t topVertex = 0;
    for (std::size_t i = 0; i < mesh_.positions.size(); ++i)
        if (mesh_.positions[i][2] > mesh_.positions[topVertex][2]) topVertex = i;
    landmark("head_top", toVec3(mesh_.positions[topVertex]));
    std::vector<std::vector<std::uint32_t>> around(mesh_.positions.size());
    for (const auto& f : mesh_.triangles)
        for (int e = 0; e < 3; ++e) around[f[e]].push_back(f[(e + 1) % 3]), around[f[(e + 1) % 3]].push_back(f[e]);
    std::vector<std::uint32_t> stack{std::uint32_t(topVertex)};
    head_[topVertex] = 1;
    while (!stack.empty()) {
        std::uint32_t v = stack.back();
        stack.pop_back();
        for (std::uint32_t w : around[v])
            if (!head_[w] && inHead(w)) head_[w] = 1, stack.push_back(w);
    }
    headBottom_ = zBase;
}

double Segmenter::midline(double z) const {
    double za = crotch_.z(), zb = sliceHeight(kNeck_);
    double t = std::clamp((z - za) / (zb - za), 0.0, 1.0);
    double ua = legMidline();
    return ua + t * (neckU_ - ua);
}

// Walking out from the midline along the AP-thickness profile: the trunk ends at a gap, or at
// a valley deep enough to be the seam of a touching arm, or where the body ends.
SideLimit Segmenter::sideLimit(const std::vector<double>& t, const std::vector<double>& all, int c, int side) const {
    constexpr double du = 0.0025;
    SideLimit limit;
    const int n = int(t.size());
    if (t[c] <= 0) return limit;
    double peakBefore = t[c];
    for (int i = c + side; i > 0 && i < n - 1; i += side) {
        if (t[i] <= 1e-6) {
            limit.edge = std::abs(i - c) * du;
            for (int j = i; j > 0 && j < n && std::abs(j - i) * du < 0.4; j += side) limit.arm |= all[j] > 0.01;
            return limit;
        }
        peakBefore = std::max(peakBefore, t[i]);
        if (!(t[i] < t[i - side] && t[i] <= t[i + side])) continue;
        double after = 0;
        for (int j = i; j > 0 && j < n && t[j] > 1e-6 && std::abs(j - i) * du < 0.15; j += side) after = std::max(after, t[j]);
        double depth = std::min(after, peakBefore) - t[i];
        if (after >= 0.03 && depth >= std::max(0.25 * after, 0.012)) {
            limit.edge = std::abs(i - c) * du, limit.arm = true, limit.valley = true;
            return limit;
        }
    }
    return limit;
}

// Between the crotch and the neck the trunk crosses each section as one loop, its largest; an
// arm touching it is part of that loop and parted from it by the lateral limits. Every other loop
// is a limb's: an arm beside the trunk, or forearms and hands held in front of the abdomen (hands
// joined) or behind the back, which lie within the trunk's lateral extent. The limits are found
// on the trunk's loop alone and the other loops take no trunk label (segment.body 36: with
// hands joined the trunk had taken the forearms and hands, which also hid the trunk's side
// in the thickness profile, and the waist girth read 0.2-0.4 m long).
void Segmenter::findTrunkLoops() {
    trunkLoop_.assign(slices_.size(), -1);
    const int kTop = sliceIndex(sliceHeight(kNeck_) + 0.05);
    for (int k = kCrotch_ + 1; k <= kTop; ++k) {
        const auto& loops = slices_[std::size_t(k)];
        for (std::size_t l = 0; l < loops.size(); ++l)
            if (loops[l].closed && (trunkLoop_[std::size_t(k)] < 0 || loops[l].area() > loops[std::size_t(trunkLoop_[std::size_t(k)])].area()))
                trunkLoop_[std::size_t(k)] = int(l);
    }
}

// The loop of slice k whose polyline passes nearest to uv, within a section step.
std::optional<std::size_t> Segmenter::nearestLoop(const Vec2& uv, int k) const {
    const auto& loops = slices_[std::size_t(k)];
    std::optional<std::size_t> nearest;
    double best = step_ * step_;
    for (std::size_t l = 0; l < loops.size(); ++l)
        for (std::size_t a = 0, m = loops[l].points.size(); a + (loops[l].closed ? 0 : 1) < m; ++a)
            if (double d = segmentDistanceSquared(uv, loops[l].points[a], loops[l].points[(a + 1) % m]); d < best) best = d, nearest = l;
    return nearest;
}

// What a vertex at uv lies on in slice k: inside a loop or within a step of its polyline (a
// forearm held in front runs nearly level, so its upper skin lies over its section below, not
// beside it). Slices without a trunk loop count as the trunk's, so they never take a label off.
Segmenter::On Segmenter::onWhat(const Vec2& uv, int k) const {
    if (k < 0 || k >= int(slices_.size()) || trunkLoop_[std::size_t(k)] < 0) return On::Trunk;
    const auto& loops = slices_[std::size_t(k)];
    std::optional<std::size_t> on;
    for (std::size_t l = 0; l < loops.size() && !on; ++l)
        if (loops[l].closed && loops[l].contains(uv)) on = l;
    if (!on) on = nearestLoop(uv, k);
    if (!on) return On::Nothing;
    return int(*on) == trunkLoop_[std::size_t(k)] || !loops[*on].closed ? On::Trunk : On::Limb;
}

// A vertex lies on a limb's loop when one of the two slices around it has it on a closed loop
// other than the trunk's and neither on the trunk's. A limb fused to the trunk's loop for a
// slice or two (the remesh bridges a forearm held close to the belly where the scanner saw no
// gap) puts its vertices on the trunk's loop; but a trunk is continuous in height, so a vertex
// that 1.5 cm above and below lies off the trunk's loop, and on a limb's in one of them, is
// the limb's.
bool Segmenter::onLimbLoop(const Vec2& uv, double z) const {
    const int below = int(std::floor((z - z0_) / step_ - 0.5)), reach = std::max(1, int(std::lround(0.015 / step_)));
    bool limbs = false;
    for (int k = below - reach; k <= below + 1 + reach && !limbs; ++k)
        limbs = k >= 0 && k < int(slices_.size()) && trunkLoop_[std::size_t(k)] >= 0 && slices_[std::size_t(k)].size() > 1;
    if (!limbs) return false;
    On a = onWhat(uv, below), b = onWhat(uv, below + 1);
    if (a != On::Trunk && b != On::Trunk) return a == On::Limb || b == On::Limb;
    On lo = onWhat(uv, below - reach), hi = onWhat(uv, below + 1 + reach);
    return lo != On::Trunk && hi != On::Trunk && (lo == On::Limb || hi == On::Limb);
}

// A forearm or elbow pressed against the trunk (hands joined; or bridged by the remesh where the
// scanner saw no gap) joins the trunk's loop over a span of sections, and there the trunk's
// lateral limit, or its front or back, jumps out to the limb's far side and back. A trunk's own
// outline does not: below the axillae, a jump out by more than 1 cm that comes back within 10 cm
// is a fused limb. Across it the lateral limits are interpolated from the sections just below
// and above it, and so is the trunk's outline (labelVertices).
void Segmenter::bridgeFusedSpans() {
    constexpr double kJump = 0.01, kMaxSpan = 0.10;
    const int maxSpan = int(std::lround(kMaxSpan / step_)), n = int(slices_.size());
    const int top = std::min({kAxilla_[0], kAxilla_[1], n});
    auto mark = [&](const std::vector<std::pair<int, int>>& spans) {
        for (auto [below, above] : spans)
            for (int k = below + 1; k < above; ++k) {
                FusedSpan& f = fused_[std::size_t(k)];
                f.below = f.below < 0 ? below : std::min(f.below, below), f.above = std::max(f.above, above);
            }
    };
    for (int s = 0; s < 2; ++s) {
        std::vector<double> edges(slices_.size(), kNaN);
        for (int k = kCrotch_ + 1; k < top; ++k)
            if (trunkLoop_[std::size_t(k)] >= 0) edges[std::size_t(k)] = limits_[s][std::size_t(k)].edge;
        std::vector<std::pair<int, int>> spans = jumpSpans(edges, kCrotch_ + 1, top, kJump, maxSpan);
        for (auto [below, above] : spans)
            for (int k = below + 1; k < above; ++k) {
                double t = double(k - below) / (above - below);
                SideLimit& l = limits_[s][std::size_t(k)];
                l.edge = (1 - t) * limits_[s][std::size_t(below)].edge + t * limits_[s][std::size_t(above)].edge, l.valley = false;
            }
        mark(spans);
    }
    std::vector<double> front(slices_.size(), kNaN), back(slices_.size(), kNaN); // back negated: out is up
    for (int k = kCrotch_ + 1; k < top; ++k) {
        if (trunkLoop_[std::size_t(k)] < 0) continue;
        double lo = 1e300, hi = -1e300;
        for (const Vec2& q : slices_[std::size_t(k)][std::size_t(trunkLoop_[std::size_t(k)])].points) lo = std::min(lo, q.y()), hi = std::max(hi, q.y());
        front[std::size_t(k)] = hi, back[std::size_t(k)] = -lo;
    }
    mark(jumpSpans(front, kCrotch_ + 1, top, kJump, maxSpan));
    mark(jumpSpans(back, kCrotch_ + 1, top, kJump, maxSpan));
}

void Segmenter::findLateralLimits() {
    constexpr double du = 0.0025, reach = 0.6;
    // A valley limit moves in to the measured trunk skin by more than the profile's step, and by
    // less than a crease's depth: a larger gap means the trunk's side itself was not seen.
    constexpr double kFillTolerance = 0.002, kMaxFillShift = 0.02;
    const int samples = int(2 * reach / du) + 1, centre = samples / 2;
    for (auto& l : limits_) l.assign(slices_.size(), SideLimit{});
    fused_.assign(slices_.size(), FusedSpan{});
    tbb::parallel_for(kCrotch_ + 1, kNeckBase_ + 1, [&](int k) {
        double x0 = midline(sliceHeight(k));
        const std::vector<SectionLoop> trunk = trunkLoop_[std::size_t(k)] < 0 ? slices_[k] : std::vector{slices_[k][std::size_t(trunkLoop_[k])]};
        std::vector<double> raw = thicknessAcross(trunk, x0 - reach, du, samples), t(raw.size());
        const std::vector<double> all = thicknessAcross(slices_[k], x0 - reach, du, samples);
        for (int i = 0; i < samples; ++i) // 3-tap smoothing against scan noise; keeps zeros (gaps) exact
            t[i] = raw[i] <= 0 ? 0 : (raw[std::max(i - 1, 0)] + raw[i] + raw[std::min(i + 1, samples - 1)]) / 3;
        for (int s = 0; s < 2; ++s) {
            int side = s == 0 ? +1 : -1;
            SideLimit& limit = limits_[s][k];
            limit = sideLimit(t, all, centre, side);
            if (!limit.valley) continue;
            double skin = measuredTrunkReach(trunk, x0, side, limit.edge);
            if (skin < limit.edge - kFillTolerance && skin > limit.edge - kMaxFillShift) limit.edge = skin;
        }
    });
    // Axilla: the highest section with an arm beside the trunk, or (arms raised) the section
    // below the one where the body's reach jumps outward.
    double edges[2] = {kNaN, kNaN};
    bool valleys[2] = {false, false};
    for (int s = 0; s < 2; ++s) {
        const auto& lim = limits_[s];
        // Start below the shoulder line: the neck-to-deltoid dip above it is not an axilla.
        for (int k = kNeckBase_ - 1 - int(0.04 * height_ / step_); k > kCrotch_ + 1; --k) {
            bool jump = !std::isnan(lim[k + 1].edge) && !std::isnan(lim[k].edge) && lim[k + 1].edge - lim[k].edge > 0.08;
            if (lim[k].arm || jump) {
                // Arms raised to the side (T-pose: the reach just above is over 0.4 m, or beyond the
                // profile): below the jump the armpit's web still widens the sections, by more than
                // half a step per step; the trunk's own side is steeper.
                bool raised = false;
                for (int j = k + 1; j <= k + 4 && j < int(lim.size()); ++j) raised |= !(lim[j].edge <= 0.4);
                if (jump && raised)
                    while (k - 1 > kCrotch_ + 1 && !std::isnan(lim[k - 1].edge) && lim[k].edge - lim[k - 1].edge > 0.5 * step_) --k;
                kAxilla_[s] = k;
                std::vector<double> near;
                for (int j = k; j > k - 3 && j > kCrotch_; --j)
                    if (!std::isnan(lim[j].edge)) near.push_back(lim[j].edge);
                std::sort(near.begin(), near.end());
                edges[s] = near.empty() ? lim[k].edge : near[near.size() / 2];
                valleys[s] = lim[k].valley;
                break;
            }
        }
    }
    if (kAxilla_[0] < 0 && kAxilla_[1] < 0) {
        issue("no arm found beside the trunk: lateral trunk limits are guessed");
        int k = sliceIndex(z0_ + 0.7 * height_);
        edges[0] = limits_[0][k].edge, edges[1] = limits_[1][k].edge;
        kAxilla_[0] = kAxilla_[1] = k;
    }
    for (int s = 0; s < 2; ++s)
        if (kAxilla_[s] < 0) {
            issue(fmt::format("no {} arm found: its trunk limit mirrors the other side", s == 0 ? "left" : "right"));
            kAxilla_[s] = kAxilla_[1 - s], edges[s] = edges[1 - s];
        }
    halfWidth_ = (edges[0] + edges[1]) / 2; // symmetrised, as in the thesis
    planeSlack_ = valleys[0] && valleys[1] ? 0 : step_ / 2;
    if (!(halfWidth_ > 0)) throw SegmentationError("no lateral trunk limits found");
    if (std::abs(edges[0] - edges[1]) > 0.25 * halfWidth_)
        issue(fmt::format("lateral trunk limits are asymmetric ({:.0f} and {:.0f} mm)", 1000 * edges[0], 1000 * edges[1]));
    for (int s = 0; s < 2; ++s) {
        double z = sliceHeight(kAxilla_[s]), sign = s == 0 ? 1 : -1, u = midline(z) + sign * halfWidth_;
        double v = (legLeft_.y() + legRight_.y()) / 2;
        axilla_[s] = left_ * u + anterior_ * v + kUp * z;
    }
    bridgeFusedSpans();
}

// The shoulders: the highest points of the trunk surface in the two lateral limit planes.
void Segmenter::findShoulders() {
    MeshSlicer side(mesh_, left_, anterior_, kUp);
    for (int s = 0; s < 2; ++s) {
        double sign = s == 0 ? 1 : -1, z = axilla_[s].z(), u = midline(z) + sign * halfWidth_;
        double best = -1e300, v = 0;
        for (const auto& loop : side.section(u))
            for (const Vec2& p : loop.points)
                if (p.y() >= z && p.y() <= z + 0.25 && p.y() > best) best = p.y(), v = p.x();
        if (best < z) {
            issue(fmt::format("no {} shoulder found above the axilla", s == 0 ? "left" : "right"));
            best = z + 0.05, v = axilla_[s].dot(anterior_);
        }
        shoulder_[s] = left_ * u + anterior_ * v + kUp * best;
        double vMid = axilla_[s].dot(anterior_);
        armRoot_[s] = left_ * u + anterior_ * vMid + kUp * ((z + best) / 2);
    }
    landmark("axilla_l", axilla_[0]), landmark("axilla_r", axilla_[1]);
    landmark("shoulder_l", shoulder_[0]), landmark("shoulder_r", shoulder_[1]);
    landmark("arm_attachment_l", armRoot_[0]), landmark("arm_attachment_r", armRoot_[1]);
    double zc = crotch_.z();
    landmark("leg_attachment_l", slicer_->point(legLeft_, zc));
    landmark("leg_attachment_r", slicer_->point(legRight_, zc));
}

// Outside the trunk's outline, by more than a step, where a limb is fused to it in either slice
// around p: the signed distances to the outlines below and above the span, interpolated.
bool Segmenter::outsideFusedOutline(const Vec3& p) const {
    const int below = int(std::floor((p.z() - z0_) / step_ - 0.5));
    const Vec2 uv = slicer_->project(p);
    for (int k : {below, below + 1}) {
        if (k < 0 || k >= int(fused_.size()) || fused_[std::size_t(k)].below < 0) continue;
        const FusedSpan& f = fused_[std::size_t(k)];
        double t = (p.z() - sliceHeight(f.below)) / (sliceHeight(f.above) - sliceHeight(f.below));
        double d = (1 - t) * signedDistance(slices_[std::size_t(f.below)][std::size_t(trunkLoop_[std::size_t(f.below)])], uv) +
                   t * signedDistance(slices_[std::size_t(f.above)][std::size_t(trunkLoop_[std::size_t(f.above)])], uv);
        if (d > step_) return true;
    }
    return false;
}

void Segmenter::labelVertices() {
    const std::size_t n = mesh_.positions.size();
    auto& labels = out_.labels;
    labels.assign(n, kUnlabelled);
    const double zCrotch = crotch_.z(), zNeck = sliceHeight(kNeck_) + 0.05; // trunk may reach above the neck base beside it
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 p = toVec3(mesh_.positions[i]);
        if (head_[i]) {
            labels[i] = kHead;
            continue;
        }
        if (p.z() < zCrotch || p.z() > zNeck) continue;
        int k = sliceIndex(p.z());
        double d = p.dot(left_) - midline(p.z());
        int s = d >= 0 ? 0 : 1;
        const SideLimit& own = limits_[s][k];
        bool planes = k >= kAxilla_[s] || std::isnan(own.edge);
        // A gap's edge is the last profile sample inside the trunk, up to one sample short of its
        // wall: the slack takes the wall in. A valley is the seam itself: no slack, or the trunk
        // takes a strip of the touching arm (chest breadth +2.0 mm and arm girth -0.7 mm on the
        // validation cohort with it).
        double limit = planes ? halfWidth_ : own.edge, slack = planes ? planeSlack_ : own.valley ? 0 : step_ / 2;
        if (outsideFusedOutline(p)) continue;
        if (std::abs(d) <= limit + slack && !onLimbLoop(slicer_->project(p), p.z())) labels[i] = kTrunk;
    }
    growPelvis();
    // Arms and legs compete for the rest by geodesic distance from seeds at their roots, so a
    // hand resting on a thigh stays with its arm and touching legs split along their seam.
    using Item = std::pair<float, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    geodesic_.assign(n, std::numeric_limits<float>::infinity());
    std::vector<std::int32_t> owner(n, kUnlabelled);
    // Leg seeds: the skin of the leg loops in the 5 cm below the crotch, each vertex judged by the
    // section loop it lies on at its own height (a merged loop of touching legs is shared at the
    // midline), so a hand hanging there or resting on a thigh, a loop of its own, seeds nothing
    // (segment.body 13: a test of distance from the leg loop's centre let the hand of MakeHuman's
    // thin female, arms touching, seed a leg, which then took its forearm: arms 0.164).
    const double zSeedLow = zCrotch - 0.05, uMid = legMidline();
    const int kSeedLow = sliceIndex(zSeedLow), kSeedHigh = sliceIndex(zCrotch);
    std::vector<std::vector<std::size_t>> legLoops(std::size_t(kSeedHigh - kSeedLow + 1));
    for (int k = kSeedLow; k <= kSeedHigh; ++k)
        for (const Vec2& centre : {legLeft_, legRight_}) {
            const auto& loops = slices_[std::size_t(k)];
            std::optional<std::size_t> best;
            double bestDistance = 1e300;
            for (std::size_t l = 0; l < loops.size(); ++l)
                if (loops[l].closed) {
                    double d = loops[l].contains(centre) ? 0 : (loops[l].centroid() - centre).norm();
                    if (d < bestDistance) bestDistance = d, best = l;
                }
            if (best) legLoops[std::size_t(k - kSeedLow)].push_back(*best);
        }
    // A vertex lies on a loop when the loop's polyline passes within a section step of it in one
    // of the two slices around it: one a few millimetres off a slice plane is that close to the
    // loop of its own surface, while a finger beside a thigh is not, whichever loop is nearest.
    auto nearestLoopIsLeg = [&](const Vec2& uv, int k) {
        std::optional<std::size_t> nearest = nearestLoop(uv, k);
        const auto& legs = legLoops[std::size_t(k - kSeedLow)];
        return nearest && std::find(legs.begin(), legs.end(), *nearest) != legs.end();
    };
    auto onLegLoop = [&](const Vec2& uv, double z) {
        const int below = int(std::floor((z - z0_) / step_ - 0.5));
        for (int k : {below, below + 1})
            if (k >= kSeedLow && k <= kSeedHigh && nearestLoopIsLeg(uv, k)) return true;
        return false;
    };
    for (std::size_t i = 0; i < n; ++i) {
        if (labels[i] != kUnlabelled) continue;
        Vec3 p = toVec3(mesh_.positions[i]);
        Vec2 uv = slicer_->project(p);
        double d = uv.x() - midline(p.z());
        std::int32_t seed = kUnlabelled;
        for (int s = 0; s < 2; ++s) {
            double sign = s == 0 ? 1 : -1, za = axilla_[s].z();
            if (sign * d > halfWidth_ && p.z() >= za - 0.03 && p.z() <= za + 0.1) seed = s == 0 ? kArmLeft : kArmRight;
        }
        if (p.z() < zCrotch && p.z() > zSeedLow && onLegLoop(uv, p.z())) seed = uv.x() >= uMid ? kLegLeft : kLegRight;
        if (seed != kUnlabelled) owner[i] = seed, geodesic_[i] = 0, queue.emplace(0.0f, std::uint32_t(i));
    }
    const geometry::VertexAdjacency adj = geometry::vertexAdjacency(mesh_); // for the geodesic competition
    while (!queue.empty()) {
        auto [d, v] = queue.top();
        queue.pop();
        if (d > geodesic_[v]) continue;
        for (std::uint32_t e = adj.start[v]; e < adj.start[v + 1]; ++e) {
            std::uint32_t w = adj.next[e];
            float dw = d + adj.length[e];
            if (labels[w] != kUnlabelled || dw >= geodesic_[w]) continue;
            geodesic_[w] = dw, owner[w] = owner[v];
            queue.emplace(dw, w);
        }
    }
    for (std::size_t i = 0; i < n; ++i)
        if (labels[i] == kUnlabelled) labels[i] = owner[i];
    assignLooseFragments(adj);
    sideLegsBySection();
}

// Left and right leg by the section loops below the crotch. The geodesic competition alone lets
// one leg's front cross where touching thighs or knees fuse and run down the other's inner
// side (seen on arms-relaxed validation bodies: a third of a thigh's section mislabelled, its
// girth 7-11 cm too large). A standing body's legs do not cross its mid-sagittal plane: a loop
// of one leg (or of a leg with a hand on it) lies on one side of that plane and takes that
// side's label; a loop of touching legs spans the plane and is parted at it. The plane is followed
// down section by section (midway between the two legs' loops where they are apart), so that a
// body leaning sideways keeps each leg on its side down to the foot.
void Segmenter::sideLegsBySection() {
    auto& labels = out_.labels;
    struct LoopSide {
        double lo = 1e300, hi = -1e300, centroid = 0, area = 0;
        /// Spanning the plane by more than a quarter of its width on each side: touching legs.
        bool spans(double mid) const { return lo < mid - 0.25 * (hi - lo) && hi > mid + 0.25 * (hi - lo); }
    };
    const std::size_t below = std::size_t(sliceIndex(crotch_.z())) + 1; // the slices a leg vertex can use
    std::vector<std::vector<LoopSide>> sides(below);
    for (std::size_t k = 0; k < below; ++k)
        for (const SectionLoop& loop : slices_[k]) {
            LoopSide s;
            for (const Vec2& q : loop.points) s.lo = std::min(s.lo, q.x()), s.hi = std::max(s.hi, q.x());
            s.centroid = loop.centroid().x(), s.area = loop.area();
            sides[k].push_back(s);
        }
    // The plane's offset per section, from the crotch down: midway between the two largest loops
    // where the second is a leg's (half the largest's area at least: two legs at one height are
    // alike, joined hands are less); a lone loop that spans the plane is touching legs, parted at
    // its centroid; anything else (one leg's loop, no loop) keeps the offset of the section above.
    std::vector<double> mid(below, legMidline());
    for (std::size_t k = below; k-- > 0;) {
        if (k + 1 < below) mid[k] = mid[k + 1];
        std::vector<LoopSide> loops = sides[k];
        std::sort(loops.begin(), loops.end(), [](const LoopSide& a, const LoopSide& b) { return a.area > b.area; });
        if (loops.size() >= 2 && loops[1].area >= 0.5 * loops[0].area)
            mid[k] = (loops[0].centroid + loops[1].centroid) / 2;
        else if (!loops.empty() && loops[0].spans(mid[k]))
            mid[k] = loops[0].centroid;
    }
    tbb::parallel_for(std::size_t(0), labels.size(), [&](std::size_t i) {
        if (labels[i] != kLegLeft && labels[i] != kLegRight) return;
        Vec3 p = toVec3(mesh_.positions[i]);
        if (p.z() >= crotch_.z()) return;
        int k = std::clamp(int(std::lround((p.z() - z0_) / step_ - 0.5)), 0, int(below) - 1);
        Vec2 uv = slicer_->project(p);
        const auto& loops = slices_[k];
        int nearest = -1;
        double best = 1e300;
        for (std::size_t l = 0; l < loops.size(); ++l)
            for (const Vec2& q : loops[l].points)
                if (double d = (q - uv).squaredNorm(); d < best) best = d, nearest = int(l);
        double u = uv.x();
        if (nearest >= 0 && !sides[k][std::size_t(nearest)].spans(mid[std::size_t(k)])) u = sides[k][std::size_t(nearest)].centroid;
        labels[i] = u >= mid[std::size_t(k)] ? kLegLeft : kLegRight;
    });
}

// Below the level where the legs join, the trunk goes on in two places the rig and an
// anatomist give it: behind, the buttocks hang down to the gluteal folds (about 4% of the
// stature); in the middle, the pubic region and perineum reach down to the crotch between the
// thighs, bounded in front by the groin folds that run obliquely from the hips down to it.
// The folds are modelled as a V from the leg centres at the joined level down to the crotch.
// The surface in either region that is contiguous with the trunk joins it.
void Segmenter::growPelvis() {
    auto& labels = out_.labels;
    const double zCrotch = crotch_.z(), vCrotch = crotch_.dot(anterior_), zBottom = crotchBottom_.z();
    const double uMid = legMidline(), halfSpan = (legLeft_.x() - legRight_.x()) / 2;
    auto candidate = [&](std::uint32_t i) {
        Vec3 p = toVec3(mesh_.positions[i]);
        if (labels[i] != kUnlabelled || p.z() >= zCrotch) return false;
        bool buttock = p.z() > zCrotch - 0.04 * height_ && p.dot(anterior_) < vCrotch;
        bool pubic = p.z() > zBottom && std::abs(p.dot(left_) - uMid) < halfSpan * (p.z() - zBottom) / (zCrotch - zBottom);
        return buttock || pubic;
    };
    std::vector<std::vector<std::uint32_t>> around(mesh_.positions.size());
    for (const auto& f : mesh_.triangles)
        for (int e = 0; e < 3; ++e) around[f[e]].push_back(f[(e + 1) % 3]), around[f[(e + 1) % 3]].push_back(f[e]);
    std::vector<std::uint32_t> stack;
    for (std::uint32_t i = 0; i < labels.size(); ++i)
        if (labels[i] == kTrunk) stack.push_back(i);
    while (!stack.empty()) {
        std::uint32_t v = stack.back();
        stack.pop_back();
        for (std::uint32_t w : around[v])
            if (candidate(w)) labels[w] = kTrunk, stack.push_back(w);
    }
}

// A piece no seed reached (a separate fragment: a foot of a phantom, a scan island) takes the
// label of the labelled vertex nearest to its centroid.
void Segmenter::assignLooseFragments(const geometry::VertexAdjacency& adj) {
    auto& labels = out_.labels;
    std::vector<std::uint32_t> labelled;
    for (std::uint32_t i = 0; i < labels.size(); ++i)
        if (labels[i] != kUnlabelled) labelled.push_back(i);
    if (labelled.empty()) return;
    std::vector<char> seen(labels.size(), 0);
    for (std::uint32_t start = 0; start < labels.size(); ++start) {
        if (labels[start] != kUnlabelled || seen[start]) continue;
        std::vector<std::uint32_t> piece{start};
        seen[start] = 1;
        Vec3 centre = Vec3::Zero();
        for (std::size_t q = 0; q < piece.size(); ++q) {
            std::uint32_t v = piece[q];
            centre += toVec3(mesh_.positions[v]);
            for (std::uint32_t e = adj.start[v]; e < adj.start[v + 1]; ++e)
                if (std::uint32_t w = adj.next[e]; labels[w] == kUnlabelled && !seen[w]) seen[w] = 1, piece.push_back(w);
        }
        centre /= double(piece.size());
        std::uint32_t nearest = labelled.front();
        double best = 1e300;
        for (std::uint32_t i : labelled)
            if (double d = (toVec3(mesh_.positions[i]) - centre).squaredNorm(); d < best) best = d, nearest = i;
        for (std::uint32_t v : piece) labels[v] = labels[nearest];
    }
}

// The trunk axis: a line through the centroids of the trunk's own sections (arms clipped off
// at the lateral limits), between just above the crotch and the axillae.
void Segmenter::fitTrunkAxis() {
    std::vector<Vec3> centres;
    int kTop = std::min(kAxilla_[0], kAxilla_[1]);
    for (int k = kCrotch_ + sliceIndex(z0_ + 0.04 * height_) - sliceIndex(z0_); k < kTop; ++k) {
        double z = sliceHeight(k), x0 = midline(z);
        double limL = std::isnan(limits_[0][k].edge) ? halfWidth_ : limits_[0][k].edge;
        double limR = std::isnan(limits_[1][k].edge) ? halfWidth_ : limits_[1][k].edge;
        double bestArea = 0;
        Vec2 best = Vec2::Zero();
        for (const auto& loop : slices_[k]) {
            if (!loop.closed) continue;
            auto part = clipHalfPlane(clipHalfPlane(loop.points, Vec2(1, 0), x0 + limL), Vec2(-1, 0), -(x0 - limR));
            if (part.size() < 3) continue;
            double area = polygonArea(part);
            if (area > bestArea) bestArea = area, best = polygonCentroid(part);
        }
        if (bestArea > 0) centres.push_back(slicer_->point(best, z));
    }
    TrunkFrame& f = out_.frame;
    Vec3 mean = crotch_, axis = kUp;
    if (centres.size() >= 5) {
        mean = Vec3::Zero();
        for (const Vec3& c : centres) mean += c;
        mean /= double(centres.size());
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (const Vec3& c : centres) cov += (c - mean) * (c - mean).transpose();
        axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
        if (axis.z() < 0) axis = -axis;
    } else {
        issue("too few trunk sections to fit the trunk axis: vertical assumed");
    }
    f.axis = axis;
    f.anterior = (anterior_ - axis * anterior_.dot(axis)).normalized();
    f.left = axis.cross(f.anterior);
    f.origin = mean + axis * (crotch_ - mean).dot(axis);
    auto along = [&](const Vec3& p) { return (p - f.origin).dot(axis); };
    f.crotch = 0;
    f.axilla = along((axilla_[0] + axilla_[1]) / 2);
    f.shoulder = along((shoulder_[0] + shoulder_[1]) / 2);
    f.neck = along(slicer_->point(neckCentre_, sliceHeight(kNeck_)));
    f.lateralHalfWidth = halfWidth_;
}

void Segmenter::buildStickFigure() {
    nodes::ShapeGraph& g = out_.stickFigure;
    // Per limb: the farthest point from its root (hand, foot) and the middle band (elbow, knee).
    const std::int32_t limbs[4] = {kArmLeft, kArmRight, kLegLeft, kLegRight};
    Vec3 end[4], middle[4];
    for (int l = 0; l < 4; ++l) {
        float far = 0;
        std::size_t farthest = 0;
        for (std::size_t i = 0; i < out_.labels.size(); ++i)
            if (out_.labels[i] == limbs[l] && std::isfinite(geodesic_[i]) && geodesic_[i] > far) far = geodesic_[i], farthest = i;
        Vec3 sum = Vec3::Zero();
        int count = 0;
        for (std::size_t i = 0; i < out_.labels.size(); ++i)
            if (out_.labels[i] == limbs[l] && geodesic_[i] > 0.45f * far && geodesic_[i] < 0.55f * far)
                sum += toVec3(mesh_.positions[i]), ++count;
        end[l] = toVec3(mesh_.positions[farthest]);
        middle[l] = count ? Vec3(sum / count) : end[l];
        if (far <= 0) issue(fmt::format("no {} found", io::bodyPartName(limbs[l])));
    }
    const TrunkFrame& f = out_.frame;
    auto add = [&](const std::string& name, const Vec3& p) { return g.addNode(toVec3f(p), name); };
    auto named = [&](const std::string& name) {
        for (const auto& [n, p] : out_.landmarks)
            if (n == name) return p;
        return Vec3(f.origin);
    };
    Vec3 headTop = named("head_top"), neckBase = named("neck_base");
    auto pelvis = add("pelvis", f.origin);
    auto base = add("neck_base", neckBase);
    auto neck = add("neck", slicer_->point(neckCentre_, sliceHeight(kNeck_)));
    auto top = add("head_top", headTop);
    g.addPolyline({pelvis, base, neck, top}, "spine");
    const char* names[4] = {"l", "r", "l", "r"};
    for (int l = 0; l < 4; ++l) {
        bool arm = l < 2;
        std::string side = names[l];
        Vec3 root = arm ? armRoot_[l] : slicer_->point(l == 2 ? legLeft_ : legRight_, crotch_.z());
        auto r = add((arm ? "shoulder_" : "hip_") + side, root);
        auto m = add((arm ? "elbow_" : "knee_") + side, middle[l]);
        auto e = add((arm ? "hand_" : "foot_") + side, end[l]);
        g.addPolyline({arm ? base : pelvis, r, m, e}, (arm ? "arm_" : "leg_") + side);
        landmark((arm ? "hand_" : "foot_") + side, end[l]);
    }
}

void Segmenter::checkPlausibility() {
    // Limbs compared by their measured skin: a remesh's fill (`measured` 0) is surface nobody saw,
    // and a web of it along one arm hanging by the trunk made that arm 1.73 times the other on a
    // virtual scan whose trunk values were within a millimetre of its source's.
    const std::vector<float>* measured = io::vertexScalar(mesh_, io::kMeasuredScalar);
    std::vector<double> area(7, 0.0);
    for (const auto& f : mesh_.triangles) {
        if (measured && (*measured)[f[0]] + (*measured)[f[1]] + (*measured)[f[2]] < 1.5f) continue;
        Vec3 a = toVec3(mesh_.positions[f[0]]), b = toVec3(mesh_.positions[f[1]]), c = toVec3(mesh_.positions[f[2]]);
        double third = (b - a).cross(c - a).norm() / 6;
        for (auto v : f) area[std::clamp(out_.labels[v], 0, 6)] += third;
    }
    auto ratioCheck = [&](std::int32_t a, std::int32_t b, const char* what) {
        double r = area[a] / std::max(area[b], 1e-12);
        if (!(r > 0.67 && r < 1.5))
            issue(fmt::format("{} {}surfaces differ left to right (ratio {:.2f})", what, measured ? "measured " : "", r));
    };
    ratioCheck(kArmLeft, kArmRight, "arm");
    ratioCheck(kLegLeft, kLegRight, "leg");
    auto fraction = [&](double z, double lo, double hi, const char* what) {
        double r = (z - z0_) / height_;
        if (r < lo || r > hi) issue(fmt::format("{} at {:.0f}% of the height, outside {:.0f}-{:.0f}%", what, 100 * r, 100 * lo, 100 * hi));
    };
    fraction(crotch_.z(), 0.38, 0.56, "crotch");
    fraction(sliceHeight(kNeck_), 0.78, 0.92, "neck");
    fraction(std::min(axilla_[0].z(), axilla_[1].z()), 0.62, 0.85, "axilla");
    double w = halfWidth_ / height_;
    if (w < 0.05 || w > 0.15) issue(fmt::format("trunk half width {:.0f}% of the height, outside 5-15%", 100 * w));
    double tilt = std::acos(std::clamp(out_.frame.axis.z(), -1.0, 1.0)) * 180 / geometry::kPi;
    if (tilt > 20) issue(fmt::format("trunk axis {:.0f} degrees from vertical", tilt));
    out_.reliable = out_.issues.empty();
}

BodySegmentation Segmenter::run() {
    // The fractions are the steps' shares of the time on a 100k-vertex remesh.
    progress(0.0, "shape");
    checkShape();
    findHorizontalFrame();
    progress(0.1, "sections");
    sliceBody();
    progress(0.15, "crotch, neck, trunk");
    findCrotch();
    findNeck();
    findTrunkLoops();
    progress(0.2, "lateral limits, shoulders");
    findLateralLimits();
    findShoulders();
    progress(0.3, "labels");
    labelVertices();
    progress(0.95, "trunk axis, stick figure");
    fitTrunkAxis();
    buildStickFigure();
    checkPlausibility();
    progress(1.0, "done");
    return std::move(out_);
}

} // namespace

BodySegmentation segmentBody(const io::Mesh& mesh, const SegmentationOptions& options) {
    if (!(options.step > 0.0005 && options.step < 0.05)) throw SegmentationError("section step must be 0.5-50 mm");
    return Segmenter(mesh, options).run();
}

} // namespace soma::segment
