#pragma once
/// \file body_fit.h
/// \brief Fits the built-in parametric body (hw/subjects/body.h) to a segmented scan and carries
/// its named landmarks onto the scan's skin: Table 1 without markers.
///
/// What it solves: a scan has skin but no named points; the template has every Table 1 landmark
/// by construction (hw/subjects/body_landmarks.cpp). Fitting the template's anthropometric
/// parameters (girths, breadths, lengths, adiposity), its posture (shoulder abduction and
/// flexion, elbow flexion, hip abduction) and a rigid placement so that its surface passes
/// through the scan's measured skin puts each template landmark where the scan's would be.
///
/// Why by hand: no packaged library fits a parametric body. The solver is a Levenberg-Marquardt
/// over Eigen's LDLT with forward differences of fixed physical steps (millimetres and degrees),
/// not Eigen's unsupported LevenbergMarquardt: that one takes steps of the order of machine
/// epsilon, and the template's girth calibration (a loop that stops at a tolerance) makes its
/// surface piecewise constant at that scale.
///
/// How: residuals are the template's signed distance at area-weighted samples of the scan's
/// measured skin (hole fill is ignored), Huber-weighted (IRLS) so that clothing folds and
/// scanner noise do not pull the fit, plus, for samples on a limb or the head, the distance to
/// the template's primitives of that part alone (segment.body's labels as correspondences, so an
/// arm is fitted to the arm). The start: the trunk frame of segment.body (axis, anterior, left,
/// stature) and ANSUR II means scaled by the stature, the arms' length and abduction and the crotch
/// height from segment.body's landmarks; both sexes are fitted and the closer kept.
/// A landmark is carried by the fitted placement and moved to the nearest point of the scan's
/// surface; its confidence follows the residuals of the skin around it.
///
/// Interruption: `progress` is called between iterations and may throw to cancel.

#include "hw/subjects/body.h"
#include "nodes/segment/body_segmentation.h"
#include "io/mesh.h"

#include <Eigen/Geometry>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace soma::fit {

struct BodyFitOptions {
    int samples = 1500;    ///< skin points the residuals are taken at
    int iterations = 30;   ///< Levenberg-Marquardt iterations at most, per sex
    double huber = 0.01;   ///< m: residuals beyond this weigh less (Huber)
    double partWeight = 1; ///< weight of the part residuals relative to the skin residuals
    /// m: the skin residual RMS beyond which the fit is refused. The virtual cohort's remeshes fit
    /// within about 2 mm; MakeHuman's and SMPL's bodies at 11-16 mm, where the landmarks lie
    /// 3-7 cm off (tests/nodes/fit), which no Table 1 allowance takes.
    double maxRms = 0.006;
    double landmarkSigma = 0.008; ///< m: local residual at which a landmark's confidence is exp(-1/2)
    /// A landmark of lower confidence is withheld (0.5: local residual RMS above 9.4 mm): where the
    /// template does not follow the skin its landmark would be centimetres off. On the virtual
    /// cohort the local RMS of every landmark stays below 9 mm but one head top's (11.6 mm).
    double minConfidence = 0.5;
    /// m: a landmark whose template point lies farther than this from measured skin (not hole fill)
    /// is withheld too: the template reaches where the scan has no body (a hand fitted past the
    /// scan's; 128 mm on one subject of the virtual cohort before the arms started from the scan).
    double maxSkinGap = 0.02;
    std::uint64_t seed = 1; ///< the sampling of the skin
    /// Called between iterations with the fraction done and what comes next; may throw to cancel.
    std::function<void(double, const std::string&)> progress;
};

/// segment.body's landmarks by name (m, scan frame): the fit starts its arms from shoulder_l/_r
/// and hand_l/_r (reach and abduction) and its crotch height from crotch; empty: ANSUR means.
using ScanLandmarks = std::map<std::string, Eigen::Vector3d>;

struct FittedLandmark {
    std::string name;
    Eigen::Vector3d position; ///< m, on the scan's surface, scan frame
    double gap = 0;           ///< m: from the template's landmark to the scan's surface
    double localRms = 0;      ///< m: skin residuals within 5 cm of it (NaN when no skin sample is that near)
    double confidence = 0;    ///< exp(-localRms^2 / (2 sigma^2)); 0 when the fit is refused
    bool withheld = false;    ///< below minConfidence, beyond maxSkinGap from skin, or the fit refused
};

struct RegionResidual {
    std::string region; ///< "head", "trunk", "arm_left", ... or "all"
    std::size_t samples = 0;
    double mean = 0, p95 = 0, max = 0; ///< m, absolute skin residuals
};

struct BodyFit {
    hw::BodyParameters parameters;    ///< fitted anthropometry
    hw::Pose pose;                    ///< fitted angles (armClearance and kneeGap NaN)
    Eigen::Isometry3d templateToScan; ///< the template's frame (z up, floor 0, facing +y) to the scan's
    std::vector<FittedLandmark> landmarks;
    std::vector<RegionResidual> residuals; ///< "all" first, then per body part
    double rms = 0;                        ///< m: skin residual RMS
    int iterations = 0;                    ///< of the kept sex
    double seconds = 0;
    bool accepted = true;            ///< false: the template does not fit (residuals above maxRms)
    std::vector<std::string> issues; ///< why not accepted, or what is doubtful
};

/// \brief Fits the built-in body to a segmented scan.
/// \param scan    segment.body's labelled mesh, metres (labels 1 head .. 6 right leg; a per-vertex
///                scalar "measured" marks measured skin, 1, against hole fill, 0: fill is ignored)
/// \param frame   the scan's trunk frame (segment.body's: origin, anterior, stature are used)
/// \param automatic segment.body's landmarks for the start, or none
/// \param options sampling, iterations, robustness, acceptance
/// \return the fitted template, its landmarks on the scan and the residuals; accepted = false
///         (with the residual in `issues`) when the template does not fit
/// \throw std::invalid_argument for a mesh without triangles, without labels on every vertex, with
///        fewer than 100 measured skin triangles, or a frame whose stature is outside 0.8-2.4 m
BodyFit fitBody(const io::Mesh& scan, const segment::TrunkFrame& frame, const ScanLandmarks& automatic = {},
                const BodyFitOptions& options = {});

} // namespace soma::fit
