// segment.body's algorithm: the body's frame and sections, then the stages of trunk_levels.cpp
// and vertex_labels.cpp, the trunk axis, the stick figure and the plausibility checks.
#include "nodes/segment/segmenter.h"
#include "geometry/constants.h"
#include "geometry/mesh_geometry.h"
#include "geometry/principal_axis.h"
#include "io/mesh_scalars.h"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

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

namespace detail {

void Segmenter::checkShape() {
    if (mesh_.triangles.empty()) throw SegmentationError("segmentation needs a triangle mesh, got a point cloud");
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const auto& p : mesh_.positions) lo = lo.cwiseMin(toVec3(p)), hi = hi.cwiseMax(toVec3(p));
    z0_ = lo.z(), height_ = hi.z() - lo.z();
    double breadth = std::max(hi.x() - lo.x(), hi.y() - lo.y());
    if (height_ < 0.9)
        throw SegmentationError(fmt::format("vertical extent {:.2f} m is too small for a standing adult body "
                                            "(a lying subject, a partial scan, or wrong units or up axis?)",
                                            height_));
    if (height_ > 2.6)
        throw SegmentationError(fmt::format("vertical extent {:.2f} m is too tall for a body (wrong units?)", height_));
    if (breadth > 1.3 * height_)
        throw SegmentationError(fmt::format(
            "the body is {:.2f} m wide but {:.2f} m tall: a lying subject or wrong up axis?", breadth, height_));
    out_.frame.stature = statureAbove(hi.z());
    if (std::size_t holes = geometry::countOpenEdges(geometry::countEdgeUses(mesh_.triangles)).boundary; holes > 0)
        issue(fmt::format("mesh is not watertight ({} boundary edges): sections and volumes near holes are unreliable",
                          holes));
}

// The floor is the stature's origin when it is known and plausible: a floor the feet sink
// into, or one far below them, is a wrong input, not a reason to report a wrong stature.
double Segmenter::statureAbove(double zTop) {
    constexpr double kFloorReach = 0.03; // m: a remesh's bulge under the soles is about 1 cm
    if (std::isnan(floor_)) return zTop - z0_;
    if (std::abs(floor_ - z0_) > kFloorReach) {
        issue(
            fmt::format("floor at z = {:.3f} m is {:.0f} mm from the body's lowest point (within {:.0f} mm expected): "
                        "stature taken from the lowest point",
                        floor_, 1000 * (floor_ - z0_), 1000 * kFloorReach));
        return zTop - z0_;
    }
    return zTop - floor_;
}

// Legs give the transverse direction (between the knees; in a stride's second run, the pelvis's
// axis) and the feet the anterior one (toes point forward), so no assumption about the file's
// facing is needed.
void Segmenter::findHorizontalFrame() {
    // A second run slices across its turned direction (a stride's pelvis, a turned trunk's shoulders).
    const Vec3 across = turned_ ? turned_->lateral : Vec3::UnitX();
    MeshSlicer flat(mesh_, kUp, across, kUp.cross(across));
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
    Vec2 lateral = turned_ ? Vec2(1, 0) : Vec2((c2 - c1).normalized()), ap(-lateral.y(), lateral.x());
    // Each foot's section centroid ahead of its own ankle's, weighted by the foot's area: the
    // centroids of all feet together mix in how far apart the feet stand, front to back in a
    // stride, wherever one foot's section is larger (a heel raised).
    auto closedAt = [&](double z) {
        std::vector<SectionLoop> loops = flat.section(z);
        loops.erase(std::remove_if(loops.begin(), loops.end(), [](const SectionLoop& l) { return !l.closed; }),
                    loops.end());
        return loops;
    };
    const std::vector<SectionLoop> feet = closedAt(z0_ + 0.015 * height_), ankles = closedAt(z0_ + 0.07 * height_);
    Vec2 ahead(0, 0);
    double footArea = 0;
    for (const SectionLoop& foot : feet) {
        const SectionLoop* ankle = nullptr;
        for (const SectionLoop& a : ankles)
            if (!ankle || (a.centroid() - foot.centroid()).norm() < (ankle->centroid() - foot.centroid()).norm())
                ankle = &a;
        if (ankle) ahead += foot.area() * (foot.centroid() - ankle->centroid()), footArea += foot.area();
    }
    double forward = footArea > 0 ? ahead.dot(ap) / footArea : 0;
    if (std::abs(forward) < 0.01) issue("front and back are undetermined: the feet do not point forward");
    if (forward < 0) ap = -ap;
    anterior_ = flat.point(ap, 0);
    left_ = kUp.cross(anterior_);
    Vec3 p1 = flat.point(c1, 0), p2 = flat.point(c2, 0);
    Vec2 u1(p1.dot(left_), p1.dot(anterior_)), u2(p2.dot(left_), p2.dot(anterior_));
    legLeft_ = u1.x() > u2.x() ? u1 : u2;
    legRight_ = u1.x() > u2.x() ? u2 : u1;
}

void Segmenter::sliceBody() {
    slicer_ = std::make_unique<MeshSlicer>(mesh_, kUp, left_, anterior_);
    slices_.resize(std::size_t(std::max(1.0, std::floor(height_ / step_))));
    tbb::parallel_for(std::size_t(0), slices_.size(),
                      [&](std::size_t k) { slices_[k] = slicer_->section(sliceHeight(int(k))); });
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
        axis = geometry::principalAxis(centres, &mean);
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
            if (out_.labels[i] == limbs[l] && std::isfinite(geodesic_[i]) && geodesic_[i] > far)
                far = geodesic_[i], farthest = i;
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
            issue(
                fmt::format("{} {}surfaces differ left to right (ratio {:.2f})", what, measured ? "measured " : "", r));
    };
    ratioCheck(kArmLeft, kArmRight, "arm");
    ratioCheck(kLegLeft, kLegRight, "leg");
    auto fraction = [&](double z, double lo, double hi, const char* what) {
        double r = (z - z0_) / height_;
        if (r < lo || r > hi)
            issue(
                fmt::format("{} at {:.0f}% of the height, outside {:.0f}-{:.0f}%", what, 100 * r, 100 * lo, 100 * hi));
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

LegsJoin Segmenter::legsJoin() const {
    return {sliceHeight(kCrotch_), crotch_, crotchBottom_, slicer_->point(legLeft_, crotch_.z()),
            slicer_->point(legRight_, crotch_.z())};
}

void Segmenter::takeLegsJoin() {
    const LegsJoin& join = *turned_->join;
    kCrotch_ = sliceIndex(join.joinedHeight);
    crotch_ = join.crotch, crotchBottom_ = join.crotchBottom;
    legLeft_ = slicer_->project(join.legLeft), legRight_ = slicer_->project(join.legRight);
    // The stages below take the left centre to lie left in this run's frame (the pelvis's span);
    // the legs are named by this frame's sides again once labelled (takeFirstRunsLegs).
    if (legLeft_.x() < legRight_.x()) std::swap(legLeft_, legRight_);
    landmark("crotch", crotchBottom_);
}

BodySegmentation Segmenter::run() {
    // The fractions are the steps' shares of the time on a 100k-vertex remesh.
    progress(0.0, "shape");
    checkShape();
    findHorizontalFrame();
    progress(0.1, "sections");
    sliceBody();
    progress(0.15, "crotch, neck, trunk");
    if (turned_ && turned_->join)
        takeLegsJoin();
    else
        findCrotch();
    findNeck();
    findTrunkLoops();
    progress(0.2, "lateral limits, shoulders");
    findLateralLimits();
    findShoulders();
    progress(0.3, "labels");
    labelVertices();
    if (turned_) takeFirstRunsLegs();
    progress(0.95, "trunk axis, stick figure");
    fitTrunkAxis();
    buildStickFigure();
    checkPlausibility();
    progress(1.0, "done");
    return std::move(out_);
}

namespace {

/// The major axis (horizontal, unit) of the largest closed loop of `mesh`'s horizontal section at
/// height `z` (m), by its points' second moments, when the loop's axes lie more than `elongation`
/// apart; nullopt for no such loop or a rounder one.
std::optional<Vec3> majorAxisAt(const io::Mesh& mesh, double z, double elongation) {
    const std::vector<SectionLoop> loops = MeshSlicer(mesh, kUp, Vec3::UnitX(), Vec3::UnitY()).section(z);
    const SectionLoop* largest = nullptr;
    for (const SectionLoop& l : loops)
        if (l.closed && (!largest || l.area() > largest->area())) largest = &l;
    if (!largest || largest->points.size() < 8) return std::nullopt;
    const Vec2 c = largest->centroid();
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const Vec2& p : largest->points) cov += (p - c) * (p - c).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const double minor = eig.eigenvalues()(0), major = eig.eigenvalues()(1);
    if (!(minor > 0) || std::sqrt(major / minor) < elongation) return std::nullopt;
    return Vec3(eig.eigenvectors()(0, 1), eig.eigenvectors()(1, 1), 0).normalized();
}

} // namespace

std::optional<Vec3> strideLateral(const io::Mesh& mesh, const BodySegmentation& first) {
    const TrunkFrame& f = first.frame;
    // A round pelvis says nothing.
    const std::optional<Vec3> axis = majorAxisAt(mesh, f.origin.z() + 0.06 * f.stature, 1.15);
    if (!axis) return std::nullopt;
    const Vec3 legs = Vec3(f.left.x(), f.left.y(), 0).normalized();
    // A standing body's knees lie a few degrees off its pelvis's axis (SCAPE's standing poses: 4);
    // a stride turns the line between them by tens of degrees.
    if (std::abs(axis->dot(legs)) > std::cos(25.0 * geometry::kPi / 180)) return std::nullopt;
    return axis;
}

std::optional<Vec3> shoulderLateral(const io::Mesh& mesh, const BodySegmentation& body) {
    double zCrotch = kNaN, zNeck = kNaN;
    for (const auto& [name, p] : body.landmarks) {
        if (name == "crotch") zCrotch = p.z();
        if (name == "neck_base") zNeck = p.z();
    }
    if (!(zNeck > zCrotch)) return std::nullopt;
    return majorAxisAt(mesh, zNeck - 0.1 * (zNeck - zCrotch), 1.4);
}

} // namespace detail

namespace {

/// Degrees between two transverse directions, sign and vertical part ignored: 0-90.
double degreesBetween(const Vec3& a, const Vec3& b) {
    const Vec3 p = Vec3(a.x(), a.y(), 0).normalized(), q = Vec3(b.x(), b.y(), 0).normalized();
    return std::acos(std::min(1.0, std::abs(p.dot(q)))) * 180 / geometry::kPi;
}

// A stride (legs apart front to back) turns the legs' frame by up to 90 degrees: the arms and
// the trunk's limits are then found across the pelvis instead, the legs kept from the first run.
// The pelvis's frame is kept only where it answers its own checks better: a pelvis turned by a
// twisting or bending pose, not by a stride, is no better guide than the knees. Nullopt: no stride.
std::optional<BodySegmentation> acrossAStride(const io::Mesh& mesh, const SegmentationOptions& options,
                                              const BodySegmentation& first) {
    const std::optional<Vec3> lateral = detail::strideLateral(mesh, first);
    if (!lateral) return std::nullopt;
    const detail::TurnedFrame stride{*lateral, first.labels, std::nullopt};
    try {
        BodySegmentation across = detail::Segmenter(mesh, options, &stride).run();
        if (across.issues.size() >= first.issues.size()) return std::nullopt;
        // Better labels, but a frame no trunk measurement was validated in (SCAPE's mesh035): flagged.
        across.issues.push_back(
            fmt::format("the legs stand in a stride (the line between the knees {:.0f} degrees off the pelvis's axis): "
                        "segmented across the pelvis, a frame the trunk measurements are not validated in",
                        degreesBetween(first.frame.left, *lateral)));
        across.reliable = false;
        return across;
    } catch (const SegmentationError&) {
        return std::nullopt;
    }
}

} // namespace

// The lateral limits are planes across one transverse direction, but a trunk can twist above its
// legs: on SCAPE's standing poses the shoulder girdle turned 19-60 degrees from the line between
// the knees, and planes across the knees' direction cut the shoulders obliquely (one deltoid and
// the arm raised forward in the trunk: AP diameter 0.41 m against the reference pose's 0.29).
// Such a trunk is segmented again across its shoulders, with the legs and their join from the
// first run; that run stands where it raises no more issues. A twist beyond 30 degrees leaves the
// pelvis read far off its own axes: flagged.
BodySegmentation segmentBody(const io::Mesh& mesh, const SegmentationOptions& options) {
    constexpr double kTwist = 12, kTwistFlagged = 30; // degrees; straight trunks: 2-5 (SCAPE)
    if (!(options.step > 0.0005 && options.step < 0.05)) throw SegmentationError("section step must be 0.5-50 mm");
    detail::Segmenter legsRun(mesh, options);
    BodySegmentation first = legsRun.run();
    std::optional<BodySegmentation> stride = acrossAStride(mesh, options, first);
    const BodySegmentation& best = stride ? *stride : first;
    const std::optional<Vec3> shoulders = detail::shoulderLateral(mesh, best);
    const double twist = shoulders ? degreesBetween(best.frame.left, *shoulders) : 0;
    if (twist < kTwist) return stride ? std::move(*stride) : std::move(first);
    const detail::TurnedFrame frame{*shoulders, first.labels, legsRun.legsJoin()};
    try {
        BodySegmentation twisted = detail::Segmenter(mesh, options, &frame).run();
        if (twisted.issues.size() + (stride ? 1 : 0) <= best.issues.size()) {
            if (stride) twisted.issues.push_back(stride->issues.back()), twisted.reliable = false;
            twisted.issues.push_back(fmt::format("the shoulders are turned {:.0f} degrees from the {}: segmented "
                                                 "across the shoulders",
                                                 twist, stride ? "pelvis" : "line between the knees"));
            if (twist > kTwistFlagged) {
                twisted.issues.back() += ", a frame the trunk measurements are not validated in";
                twisted.reliable = false;
            }
            return twisted;
        }
    } catch (const SegmentationError&) {}
    return stride ? std::move(*stride) : std::move(first);
}

} // namespace soma::segment
