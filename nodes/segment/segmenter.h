#pragma once
/// \file segmenter.h
/// \brief Internal to segment.body's algorithm (nodes/segment/body_segmentation.h): the
/// Segmenter, whose stages live in body_segmentation.cpp (frame, sections, trunk axis, checks),
/// trunk_levels.cpp (crotch, neck, lateral limits, shoulders) and vertex_labels.cpp (parts per
/// vertex). Not a public API.

#include "nodes/segment/body_segmentation.h"

#include "geometry/mesh_geometry.h"
#include "geometry/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace soma::segment::detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Vec3 kUp(0, 0, 1);

/// The trunk's limit on one side of one section: how far from the midline the trunk reaches,
/// and whether an arm lies beyond it there.
struct SideLimit {
    double edge = kNaN; ///< m from the midline
    bool arm = false;
    bool valley = false; ///< the arm touches: the limit is a valley of the thickness profile, not a gap
    bool beyond = false; ///< no limit: the body reaches on past the profile's end (an arm held out)
};

/// Sections where a limb is fused to the trunk's loop: the trunk's outline there is interpolated
/// between the sections just below (`below`) and above (`above`) the span; -1 outside spans.
struct FusedSpan {
    int below = -1, above = -1;
};

/// Where a run found the legs joining the trunk.
struct LegsJoin {
    double joinedHeight = 0;   ///< m: the section where the legs join (the trunk's start)
    Vec3 crotch, crotchBottom; ///< m: that level's point, and the crotch landmark below it
    Vec3 legLeft, legRight;    ///< m: the leg centres at that level
};

/// A second run's transverse direction (`lateral`, horizontal, unit), turned from the first run's
/// line between the knees: the pelvis's in a stride (legs apart front to back), the shoulders' on
/// a trunk twisted above the legs. The legs are the first run's (`legLabels`), whose leg analysis
/// holds in the legs' own frame; so is where they join (`join`) when given, since a search across
/// the turned direction would look across legs it does not see side by side.
struct TurnedFrame {
    Vec3 lateral;
    std::vector<std::int32_t> legLabels;
    std::optional<LegsJoin> join; ///< none: the run finds the crotch itself
};

class Segmenter {
public:
    /// \brief Holds the mesh (by reference: it must outlive the Segmenter) and the options.
    /// \param mesh    the body, metres, z up
    /// \param options section step (m), floor height, progress callback; the step is checked by
    ///                segmentBody, not here
    /// \param turned  a second run's direction and the first run's legs; null: the legs' frame
    Segmenter(const io::Mesh& mesh, const SegmentationOptions& options, const TurnedFrame* turned = nullptr)
        : mesh_(mesh), step_(options.step), floor_(options.floorHeight), progress_(options.progress), turned_(turned) {}
    /// \brief Runs every stage once (segmentBody's work).
    /// \throw SegmentationError as segmentBody, bar the step check
    BodySegmentation run();
    /// \brief Where run() found the legs joining.
    LegsJoin legsJoin() const;

private:
    void checkShape();
    double statureAbove(double zTop);
    void findHorizontalFrame();
    void sliceBody();
    void findCrotch();
    void takeLegsJoin();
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
    void takeFirstRunsLegs();
    void fitTrunkAxis();
    void buildStickFigure();
    void checkPlausibility();

    int sliceIndex(double z) const {
        return std::clamp(int(std::floor((z - z0_) / step_)), 0, int(slices_.size()) - 1);
    }
    double sliceHeight(int k) const { return z0_ + (k + 0.5) * step_; }
    double midline(double z) const; ///< u of the body midline at height z
    double legMidline() const {
        return (legLeft_.x() + legRight_.x()) / 2;
    } ///< u midway between the leg centres at the crotch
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
    const TurnedFrame* turned_;
    BodySegmentation out_;
    double z0_ = 0, height_ = 0;
    Vec3 anterior_, left_;
    std::unique_ptr<MeshSlicer> slicer_;
    std::vector<std::vector<SectionLoop>> slices_;
    Vec2 legLeft_, legRight_; ///< (u, v) leg centres at the crotch
    double planeSlack_ = 0; ///< labelling slack at the limit planes: 0 when both come from valleys (see labelVertices)
    Vec3 crotch_;           ///< where the legs join (the trunk's start)
    Vec3 crotchBottom_;     ///< the crotch landmark: the top of the gap between the legs, at or below crotch_
    int kCrotch_ = 0, kNeck_ = 0, kNeckBase_ = 0;
    Vec2 neckCentre_;
    double neckU_ = 0;
    std::vector<SideLimit> limits_[2]; ///< per slice, [0] left, [1] right
    std::vector<FusedSpan> fused_;     ///< per slice
    std::vector<int> trunkLoop_;       ///< per slice from the crotch to the neck: the trunk's own loop (-1 elsewhere)
    int kAxilla_[2] = {-1, -1};
    double halfWidth_ = 0;
    Vec3 shoulder_[2], axilla_[2], armRoot_[2];
    std::vector<char> head_;
    double headBottom_ = 0;
    std::vector<float> geodesic_;
};

/// \brief The pelvis's transverse direction when the body may stand in a stride: the major axis of
/// the trunk's section 6% of the stature above where the first run found the legs joining, when
/// that section is elongated (axes over 1.15 apart) and its axis is more than 25 degrees from the
/// first run's transverse direction (the line between the knees); nullopt otherwise.
/// \param mesh  the body, metres, z up
/// \param first the run in the legs' frame
std::optional<Vec3> strideLateral(const io::Mesh& mesh, const BodySegmentation& first);
/// \brief The shoulders' transverse direction: the major axis of the trunk's
/// section a tenth of the way down from the neck base to the crotch, the shoulder girdle, when
/// that section is elongated (axes over 1.4 apart); nullopt otherwise.
/// \param mesh the body, metres, z up
/// \param body a run's result (its crotch and neck_base landmarks)
std::optional<Vec3> shoulderLateral(const io::Mesh& mesh, const BodySegmentation& body);

} // namespace soma::segment::detail
