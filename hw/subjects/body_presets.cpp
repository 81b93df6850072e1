// The built-in body's named presets (bodies and postures), and a subject's landmark by name.
#include "hw/subjects/body.h"

#include <limits>
#include <stdexcept>

namespace soma::hw {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct NamedBody {
    const char* name;
    BodyParameters p;
};

BodyParameters female(double stature, double chest, double waist, double hip, double thigh, double calf, double arm,
                      double fore, double neck, double adiposity) {
    BodyParameters p;
    double k = stature / 1.628;
    p.sex = Sex::Female, p.stature = stature, p.chestGirth = chest, p.waistGirth = waist, p.hipGirth = hip;
    p.shoulderBreadth = 0.365 * k, p.upperArmLength = 0.311 * k, p.forearmLength = 0.241 * k,
    p.crotchHeight = 0.782 * k;
    p.thighGirth = thigh, p.calfGirth = calf, p.upperArmGirth = arm, p.forearmGirth = fore, p.neckGirth = neck;
    p.adiposity = adiposity;
    return p;
}

BodyParameters male(double stature, double chest, double waist, double hip, double thigh, double calf, double arm,
                    double fore, double neck, double adiposity, double shoulder) {
    BodyParameters p;
    double k = stature / 1.756;
    p.sex = Sex::Male, p.stature = stature, p.chestGirth = chest, p.waistGirth = waist, p.hipGirth = hip;
    p.shoulderBreadth = shoulder, p.upperArmLength = 0.335 * k, p.forearmLength = 0.268 * k, p.crotchHeight = 0.846 * k;
    p.thighGirth = thigh, p.calfGirth = calf, p.upperArmGirth = arm, p.forearmGirth = fore, p.neckGirth = neck;
    p.adiposity = adiposity;
    return p;
}

// Averages are the ANSUR II means; the others sit about 2 SD out on the girths.
const std::vector<NamedBody>& presets() {
    static const std::vector<NamedBody> list = {
        {"female-average", female(1.628, 0.947, 0.861, 1.021, 0.616, 0.373, 0.306, 0.264, 0.330, 0.4)},
        {"female-thin", female(1.650, 0.840, 0.690, 0.900, 0.520, 0.330, 0.255, 0.235, 0.300, 0.05)},
        {"female-obese", female(1.620, 1.120, 1.080, 1.200, 0.720, 0.420, 0.365, 0.295, 0.360, 0.9)},
        {"male-average", male(1.756, 1.059, 0.941, 1.020, 0.625, 0.392, 0.358, 0.310, 0.398, 0.35, 0.416)},
        {"male-athletic", male(1.800, 1.120, 0.840, 1.000, 0.630, 0.400, 0.400, 0.330, 0.410, 0.05, 0.445)},
        {"male-obese", male(1.750, 1.220, 1.180, 1.160, 0.700, 0.430, 0.390, 0.330, 0.440, 0.9, 0.430)},
    };
    return list;
}

struct NamedPose {
    const char* name;
    double armClearance, minAbduction, kneeGap;
    bool handsJoined;
};

// Arm and leg gaps rather than angles, so each posture means the same on every build.
const NamedPose kPoses[] = {
    {"standard", 0.015, 20, 0.10, false},      // ISO 20685 scanning posture: arms out 20 deg or more, feet apart
    {"arms-relaxed", 0.006, -10, 0.05, false}, // arms hang close to the trunk, not touching
    {"arms-touching", -0.008, -10, 0.05, false}, {"hands-joined", kNaN, 0, 0.05, true},
    {"legs-apart", 0.015, 20, 0.25, false},      {"legs-touching", 0.015, 20, -0.006, false},
};

} // namespace

std::vector<std::string> bodyPresetNames() {
    std::vector<std::string> names;
    for (const NamedBody& b : presets()) names.push_back(b.name);
    return names;
}

BodyParameters bodyPreset(const std::string& name) {
    std::string known;
    for (const NamedBody& b : presets()) {
        if (name == b.name) return b.p;
        known += (known.empty() ? "" : ", ") + std::string(b.name);
    }
    throw std::invalid_argument("unknown body preset '" + name + "' (presets: " + known + ")");
}

std::vector<std::string> poseNames() {
    std::vector<std::string> names;
    for (const NamedPose& p : kPoses) names.push_back(p.name);
    return names;
}

Pose posePreset(const std::string& name) {
    std::string known;
    for (const NamedPose& p : kPoses) {
        if (name == p.name) {
            Pose pose;
            pose.name = p.name;
            pose.armClearance = p.armClearance;
            pose.minShoulderAbductionDeg = p.minAbduction;
            pose.kneeGap = p.kneeGap;
            pose.handsJoined = p.handsJoined;
            return pose;
        }
        known += (known.empty() ? "" : ", ") + std::string(p.name);
    }
    throw std::invalid_argument("unknown pose '" + name + "' (poses: " + known + ")");
}

const Landmark* Subject::landmark(const std::string& name) const {
    for (const Landmark& l : landmarks)
        if (l.name == name) return &l;
    return nullptr;
}

} // namespace soma::hw
