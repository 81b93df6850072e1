// segment.body's labels per vertex: each vertex's part from the sections' limits, the legs
// told apart, the pelvis grown, loose fragments assigned.
#include "nodes/segment/segmenter.h"
#include "geometry/constants.h"
#include "geometry/mesh_geometry.h"
#include "io/mesh_scalars.h"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <numeric>
#include <queue>

namespace soma::segment::detail {

void Segmenter::labelVertices() {
    const std::size_t n = mesh_.positions.size();
    auto& labels = out_.labels;
    labels.assign(n, kUnlabelled);
    const double zCrotch = crotch_.z(),
                 zNeck = sliceHeight(kNeck_) + 0.05; // trunk may reach above the neck base beside it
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
        if (nearest >= 0 && !sides[k][std::size_t(nearest)].spans(mid[std::size_t(k)]))
            u = sides[k][std::size_t(nearest)].centroid;
        labels[i] = u >= mid[std::size_t(k)] ? kLegLeft : kLegRight;
    });
}

// A turned second run (a stride's, a twisted trunk's): the legs are the first run's, which found
// them in their own frame, named here by the side their thighs lie on just below the crotch (the
// hips are side by side in any stride). Head, trunk and arms stay this run's; what this run gave
// the legs and the first did not goes to the trunk. The leg centres follow the legs.
void Segmenter::takeFirstRunsLegs() {
    auto& labels = out_.labels;
    const auto& legs = turned_->legLabels;
    const double zCrotch = crotch_.z();
    Vec2 sum[2] = {Vec2::Zero(), Vec2::Zero()};
    int count[2] = {0, 0};
    for (std::size_t i = 0; i < legs.size() && i < labels.size(); ++i) {
        const double z = mesh_.positions[i][2];
        if ((legs[i] == kLegLeft || legs[i] == kLegRight) && z < zCrotch && z > zCrotch - 0.1) {
            const int side = legs[i] == kLegLeft ? 0 : 1;
            sum[side] += slicer_->project(toVec3(mesh_.positions[i])), ++count[side];
        }
    }
    if (count[0] == 0 || count[1] == 0) return issue("in a stride, the legs below the crotch were not found");
    const bool swap = sum[0].x() / count[0] < sum[1].x() / count[1];
    for (std::size_t i = 0; i < labels.size() && i < legs.size(); ++i) {
        if (labels[i] == kHead || labels[i] == kArmLeft || labels[i] == kArmRight) continue;
        if (legs[i] == kLegLeft || legs[i] == kLegRight)
            labels[i] = (legs[i] == kLegLeft) != swap ? kLegLeft : kLegRight;
        else if (labels[i] == kLegLeft || labels[i] == kLegRight)
            labels[i] = kTrunk;
    }
    legLeft_ = sum[swap ? 1 : 0] / count[swap ? 1 : 0];
    legRight_ = sum[swap ? 0 : 1] / count[swap ? 0 : 1];
    for (auto& [name, point] : out_.landmarks)
        if (name == "leg_attachment_l" || name == "leg_attachment_r")
            point = slicer_->point(name.back() == 'l' ? legLeft_ : legRight_, point.z());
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
        bool pubic =
            p.z() > zBottom && std::abs(p.dot(left_) - uMid) < halfSpan * (p.z() - zBottom) / (zCrotch - zBottom);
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
                if (std::uint32_t w = adj.next[e]; labels[w] == kUnlabelled && !seen[w])
                    seen[w] = 1, piece.push_back(w);
        }
        centre /= double(piece.size());
        std::uint32_t nearest = labelled.front();
        double best = 1e300;
        for (std::uint32_t i : labelled)
            if (double d = (toVec3(mesh_.positions[i]) - centre).squaredNorm(); d < best) best = d, nearest = i;
        for (std::uint32_t v : piece) labels[v] = labels[nearest];
    }
}

} // namespace soma::segment::detail
