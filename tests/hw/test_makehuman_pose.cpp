// MakeHuman posed by linear blend skinning with the default rig (needs ../shared/data; skips
// with a message when it is absent).
#include "hw/scanner/scanner.h"
#include "geometry/constants.h"
#include "hw/subjects/body.h"
#include "hw/subjects/mesh_subjects.h"
#include "geometry/proximity.h"
#include "geometry/principal_axis.h"
#include "geometry/vec3.h"

#include "tests/hw/hw_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace soma::hw;

namespace {

std::string data() { return test::sharedDataWith("makehuman/rigs"); }
#define REQUIRE_SHARED_DATA() SOMA_SKIP_WITHOUT_SHARED_DATA(data(), "MakeHuman")

const MakeHumanBody& body() {
    static MakeHumanBody b = loadMakeHumanBody(data(), {0, 0.5, 0.5});
    return b;
}

using soma::geometry::kPi;

double surfaceArea(const soma::io::Mesh& m) {
    double area = 0;
    for (const soma::io::Triangle& t : m.triangles) {
        Eigen::Vector3d a = soma::geometry::toEigen(m.positions[t[0]]);
        Eigen::Vector3d b = soma::geometry::toEigen(m.positions[t[1]]);
        Eigen::Vector3d c = soma::geometry::toEigen(m.positions[t[2]]);
        area += 0.5 * (b - a).cross(c - a).norm();
    }
    return area;
}

Eigen::Vector3d at(const soma::io::Mesh& m, std::size_t v) { return soma::geometry::toEigen(m.positions[v]); }

/// Abduction (deg, frontal plane, from straight down) of the principal axis of the upper arm's
/// skin (left-arm vertices between 30% and 90% of the rest humerus): from the skin, not the joints.
double upperArmAxisAbductionDeg(const MakeHumanBody& b, const soma::io::Mesh& m) {
    Eigen::Vector3d shoulder = b.joints[b.rig.bones[b.rig.bone("upperarm01.L")].head];
    Eigen::Vector3d elbow = b.joints[b.rig.bones[b.rig.bone("lowerarm01.L")].head];
    double length = (elbow - shoulder).norm();
    std::vector<Eigen::Vector3d> points;
    for (std::size_t v = 0; v < b.mesh.vertexCount(); ++v) {
        double along = (at(b.mesh, v) - shoulder).dot(elbow - shoulder) / length;
        if (b.mesh.labels[v] == int(BodyPart::ArmLeft) && along > 0.3 * length && along < 0.9 * length)
            points.push_back(at(m, v));
    }
    Eigen::Vector3d axis = soma::geometry::principalAxis(points);
    if (axis.z() > 0) axis = -axis;
    return std::atan2(std::abs(axis.x()), -axis.z()) * 180 / kPi;
}

} // namespace

TEST(MakeHumanPose, RestPoseReproducesTheUnposedMeshExactly) {
    REQUIRE_SHARED_DATA();
    const MakeHumanBody& b = body();
    EXPECT_EQ(skinPositions(b.rig, b.mesh.positions, restPose(b.rig)), b.mesh.positions);
    std::vector<Eigen::Vector3d> joints = posedJoints(b.rig, b.joints, restPose(b.rig));
    for (std::size_t j = 0; j < joints.size(); ++j) EXPECT_EQ(joints[j], b.joints[j]) << b.rig.jointNames[j];
}

TEST(MakeHumanPose, PosingPreservesBoneLengths) {
    REQUIRE_SHARED_DATA();
    const MakeHumanBody& b = body();
    LimbAngles angles;
    angles.armAbductionDeg = 35, angles.elbowFlexionDeg = 30, angles.hipAbductionDeg = 12;
    std::vector<Eigen::Vector3d> posed = posedJoints(b.rig, b.joints, poseSkeleton(b.rig, b.joints, angles));
    double worst = 0;
    for (const RigBone& bone : b.rig.bones) {
        double before = (b.joints[bone.tail] - b.joints[bone.head]).norm(),
               after = (posed[bone.tail] - posed[bone.head]).norm();
        worst = std::max(worst, std::abs(after - before));
    }
    std::printf("largest bone length change over %zu bones: %.2e m\n", b.rig.bones.size(), worst);
    EXPECT_LT(worst, 1e-5);
    // The elbow moved: the pose did something.
    int elbow = b.rig.bones[b.rig.bone("lowerarm01.L")].head;
    EXPECT_GT((posed[elbow] - b.joints[elbow]).norm(), 0.02);
}

TEST(MakeHumanPose, PosedArmAndThighAnglesMatchTheRequest) {
    REQUIRE_SHARED_DATA();
    const MakeHumanBody& b = body();
    double restArm = limbAbductionDeg(b.rig, b.joints, "upperarm01.L", "lowerarm01.L");
    double restAxis = upperArmAxisAbductionDeg(b, b.mesh);
    for (double request : {10.0, 20.0, 30.0}) { // the named postures span 10-21 deg
        LimbAngles angles;
        angles.armAbductionDeg = request, angles.hipAbductionDeg = 0.5 * request;
        SkeletonPose pose;
        soma::io::Mesh posed = poseMakeHumanMesh(b, angles, &pose);
        std::vector<Eigen::Vector3d> joints = posedJoints(b.rig, b.joints, pose);
        double armL = limbAbductionDeg(b.rig, joints, "upperarm01.L", "lowerarm01.L");
        double armR = limbAbductionDeg(b.rig, joints, "upperarm01.R", "lowerarm01.R");
        double thigh = limbAbductionDeg(b.rig, joints, "upperleg01.L", "lowerleg01.L");
        // The upper arm's skin turns with the humerus: its principal axis moves by the same angle.
        double axisTurn = upperArmAxisAbductionDeg(b, posed) - restAxis;
        std::printf("requested %.0f deg (rest %.1f): joints %.2f / %.2f deg, thigh %.2f deg; skin axis turned %.2f deg "
                    "(expected %.2f)\n",
                    request, restArm, armL, armR, thigh, axisTurn, request - restArm);
        EXPECT_NEAR(armL, request, 2.0);
        EXPECT_NEAR(armR, request, 2.0);
        EXPECT_NEAR(thigh, 0.5 * request, 2.0);
        EXPECT_NEAR(axisTurn, request - restArm, 2.0);
    }
}

TEST(MakeHumanPose, ArmsTouchingTouchesTheTrunkWithoutDeepInterpenetration) {
    REQUIRE_SHARED_DATA();
    const MakeHumanBody& b = body();
    LimbAngles angles = makeHumanPostureAngles(b, "arms-touching");
    soma::io::Mesh posed = poseMakeHumanMesh(b, angles);
    double clearance = makeHumanArmClearance(b, posed, BodyPart::ArmLeft);
    // Independent of the triangle distance: the nearest trunk vertex and its area normal.
    std::vector<Eigen::Vector3d> normal(posed.vertexCount(), Eigen::Vector3d::Zero());
    for (const soma::io::Triangle& t : posed.triangles) {
        Eigen::Vector3d n = (at(posed, t[1]) - at(posed, t[0])).cross(at(posed, t[2]) - at(posed, t[0]));
        for (std::uint32_t v : t) normal[v] += n;
    }
    double nearest = 1, deepest = 0;
    Eigen::Vector3d shoulder = b.joints[b.rig.bones[b.rig.bone("upperarm01.L")].head];
    Eigen::Vector3d elbow = b.joints[b.rig.bones[b.rig.bone("lowerarm01.L")].head];
    for (std::size_t v = 0; v < posed.vertexCount(); ++v) {
        double along = (at(b.mesh, v) - shoulder).dot((elbow - shoulder).normalized());
        if (posed.labels[v] != int(BodyPart::ArmLeft) || along < 0.4 * (elbow - shoulder).norm()) continue;
        double best = 1;
        std::size_t q = 0;
        for (std::size_t u = 0; u < posed.vertexCount(); ++u)
            if (posed.labels[u] == int(BodyPart::Trunk) || posed.labels[u] == int(BodyPart::LegLeft))
                if (double d = (at(posed, u) - at(posed, v)).norm(); d < best) best = d, q = u;
        nearest = std::min(nearest, best);
        if (best < 0.02) deepest = std::max(deepest, -(at(posed, v) - at(posed, q)).dot(normal[q].normalized()));
    }
    std::printf("arms-touching: abduction %.2f deg, signed clearance %.2f mm; nearest trunk/leg vertex %.2f mm, "
                "deepest arm vertex "
                "behind the trunk's vertex normal %.2f mm\n",
                angles.armAbductionDeg, clearance * 1e3, nearest * 1e3, deepest * 1e3);
    EXPECT_LT(std::abs(clearance), 0.003) << "the arm touches the trunk";
    EXPECT_LT(nearest, 0.012) << "within a vertex spacing of the trunk's vertices";
    EXPECT_LT(deepest, 0.005) << "no deep interpenetration";
}

TEST(MakeHumanPose, NamedPosturesChangeTheSkinAreaLittle) {
    REQUIRE_SHARED_DATA();
    const MakeHumanBody& b = body();
    double rest = surfaceArea(b.mesh);
    for (const std::string& name : poseNames()) {
        LimbAngles a = makeHumanPostureAngles(b, name);
        double area = surfaceArea(poseMakeHumanMesh(b, a));
        std::printf("%-14s arm %6.2f deg, elbow %4.1f deg, hip %6.2f deg%s: area %.4f m^2 (rest %.4f), %+.2f%%\n",
                    name.c_str(), a.armAbductionDeg, a.elbowFlexionDeg, a.hipAbductionDeg,
                    a.handsJoined ? " (hands joined)" : "", area, rest, 100 * (area / rest - 1));
        EXPECT_LT(std::abs(area / rest - 1), 0.02) << name << ": linear blend skinning stretches or folds the skin";
    }
}

TEST(MakeHumanPose, PosedLabelsAreTheRestLabelsAndFollowTheGeometry) {
    REQUIRE_SHARED_DATA();
    Subject rest = makeHumanSubject(data(), {0, 0.5, 0.5}, "rest");
    Subject posed = makeHumanSubject(data(), {0, 0.5, 0.5}, "legs-apart");
    EXPECT_EQ(posed.mesh.labels, rest.mesh.labels);
    // Against the geometric rule the SMPL bodies use (height bands, lateral reach), on the rest body.
    soma::io::Mesh geometric = rest.mesh;
    geometric.labels.clear();
    double trunkHalf = 0.105 * rest.stature;
    std::size_t agree = 0;
    for (std::size_t v = 0; v < geometric.vertexCount(); ++v) {
        double x = geometric.positions[v][0], z = geometric.positions[v][2] / rest.stature;
        BodyPart part = std::abs(x) > trunkHalf && z > 0.45 ? (x > 0 ? BodyPart::ArmLeft : BodyPart::ArmRight)
                        : z > 0.845                         ? BodyPart::Head
                        : z < 0.47                          ? (x > 0 ? BodyPart::LegLeft : BodyPart::LegRight)
                                                            : BodyPart::Trunk;
        agree += rest.mesh.labels[v] == int(part);
    }
    std::printf("rig labels agree with the geometric rule on %.1f%% of the vertices\n",
                100.0 * agree / geometric.vertexCount());
    EXPECT_GT(double(agree) / geometric.vertexCount(), 0.8);
}

TEST(MakeHumanPose, LandmarksMoveWithTheSkin) {
    REQUIRE_SHARED_DATA();
    Subject rest = makeHumanSubject(data(), {0, 0.5, 0.5}, "rest");
    Subject posed = makeHumanSubject(data(), {0, 0.5, 0.5}, "standard");
    ASSERT_EQ(posed.landmarks.size(), rest.landmarks.size());
    for (const char* name : {"vertex", "elbow_l", "wrist_r", "knee_l", "ankle_r"})
        ASSERT_NE(posed.landmark(name), nullptr) << name;
    // The elbow and the wrist stay one forearm apart, the wrist moves when the arm comes down.
    double restForearm = (rest.landmark("wrist_l")->position - rest.landmark("elbow_l")->position).length();
    double posedForearm = (posed.landmark("wrist_l")->position - posed.landmark("elbow_l")->position).length();
    std::printf("elbow_l-wrist_l: rest %.1f mm, standard %.1f mm; wrist_l moved %.0f mm\n", restForearm * 1e3,
                posedForearm * 1e3,
                (posed.landmark("wrist_l")->position - rest.landmark("wrist_l")->position).length() * 1e3);
    EXPECT_NEAR(posedForearm, restForearm, 0.02);
    EXPECT_GT((posed.landmark("wrist_l")->position - rest.landmark("wrist_l")->position).length(), 0.05);
    auto at = [&](std::uint32_t v) {
        const soma::io::Vec3f& p = posed.mesh.positions[v];
        return soma::geometry::toVec3d(p);
    };
    for (const Landmark& l : posed.landmarks) { // on the skin of the posed mesh (within 1 um)
        double nearest = 1e9;
        for (const soma::io::Triangle& t : posed.mesh.triangles)
            nearest = std::min(nearest,
                               soma::geometry::pointTriangleDistanceSquared(l.position, at(t[0]), at(t[1]), at(t[2])));
        EXPECT_LT(std::sqrt(nearest), 1e-6) << l.name;
    }
}

TEST(MakeHumanPose, BrokenRigFilesAreNamedInTheError) {
    REQUIRE_SHARED_DATA();
    std::string dir = ::testing::TempDir();
    std::string weights = data() + "/makehuman/rigs/default_weights.mhw";
    auto message = [&](const std::string& skeleton, const std::string& w) {
        try {
            loadMakeHumanRig(skeleton, w, 19158, 13380);
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(dir + "/missing.mhskel", weights).find("missing.mhskel"), std::string::npos);
    std::string bad = dir + "/bad.mhskel";
    std::ofstream(bad) << R"({"joints": {"a": [1]}, "bones": {"root": {"tail": "a", "parent": null}}})";
    std::string m = message(bad, weights);
    EXPECT_NE(m.find("bad.mhskel"), std::string::npos) << m;
    EXPECT_NE(m.find("'head'"), std::string::npos) << m;
    std::ofstream(bad) << R"({"joints": {"a": [99999]}, "bones": {}})";
    m = message(bad, weights);
    EXPECT_NE(m.find("below 19158"), std::string::npos) << m;
    std::ofstream(bad) << "{ not json";
    EXPECT_NE(message(bad, weights).find("expected a JSON"), std::string::npos);
    std::string badWeights = dir + "/bad.mhw";
    std::ofstream(badWeights) << R"({"weights": {"nobone": [[1, 0.5]]}})";
    m = message(data() + "/makehuman/rigs/default.mhskel", badWeights);
    EXPECT_NE(m.find("bad.mhw"), std::string::npos) << m;
    EXPECT_NE(m.find("'nobone'"), std::string::npos) << m;
}

namespace {

/// Closest pair of vertices (m) of two parts, from brute force over the posed mesh.
double closestVertices(const soma::io::Mesh& m, BodyPart a, BodyPart b, double maxRestZ, const soma::io::Mesh& rest) {
    double best = 1;
    for (std::size_t u = 0; u < m.vertexCount(); ++u) {
        if (m.labels[u] != int(a) || rest.positions[u][2] > maxRestZ) continue;
        for (std::size_t v = 0; v < m.vertexCount(); ++v)
            if (m.labels[v] == int(b)) best = std::min(best, (at(m, u) - at(m, v)).norm());
    }
    return best;
}

/// How deep a vertex of part `a` (rest height up to maxRestZ) lies inside part `b`: the most
/// negative signed distance to b's triangles, within 2 cm of them (m). The posing code bounds
/// the knees' overlap along x and places the hands by inverse kinematics; this measures both
/// against the skin itself.
double deepestInside(const soma::io::Mesh& m, BodyPart a, BodyPart b, double maxRestZ, const soma::io::Mesh& rest) {
    soma::io::Mesh part;
    part.positions = m.positions;
    for (const soma::io::Triangle& t : m.triangles)
        if (m.labels[t[0]] == int(b) && m.labels[t[1]] == int(b) && m.labels[t[2]] == int(b))
            part.triangles.push_back(t);
    const double reach = 0.02;
    soma::hw::MeshDistance distance(part, reach);
    double deepest = 0;
    for (std::size_t u = 0; u < m.vertexCount(); ++u)
        if (m.labels[u] == int(a) && rest.positions[u][2] <= maxRestZ) {
            double d = distance.signedDistance(soma::geometry::toVec3d(m.positions[u]));
            if (d > -reach) deepest = std::max(deepest, -d);
        }
    return deepest;
}

} // namespace

TEST(MakeHumanPose, HandsJoinedAndLegsTouchingBringTheLimbsTogether) {
    REQUIRE_SHARED_DATA();
    const MakeHumanBody& b = body();
    soma::io::Mesh hands = poseMakeHumanMesh(b, makeHumanPostureAngles(b, "hands-joined"));
    soma::io::Mesh legs = poseMakeHumanMesh(b, makeHumanPostureAngles(b, "legs-touching"));
    soma::io::Mesh standard = poseMakeHumanMesh(b, makeHumanPostureAngles(b, "standard"));
    auto jointZ = [&](const char* bone) { return b.joints[b.rig.bones[b.rig.bone(bone)].head].z(); };
    double wristZ = jointZ("wrist.L"), midThighZ = 0.5 * (jointZ("upperleg01.L") + jointZ("lowerleg01.L"));
    double handGap = closestVertices(hands, BodyPart::ArmLeft, BodyPart::ArmRight, wristZ, b.mesh);
    double legGap = closestVertices(legs, BodyPart::LegLeft, BodyPart::LegRight, midThighZ, b.mesh);
    double standardLegGap = closestVertices(standard, BodyPart::LegLeft, BodyPart::LegRight, midThighZ, b.mesh);
    std::printf("hands-joined: closest hand vertices %.1f mm; legs-touching: closest leg vertices below mid-thigh %.1f "
                "mm (standard %.1f mm)\n",
                handGap * 1e3, legGap * 1e3, standardLegGap * 1e3);
    double handDepth = deepestInside(hands, BodyPart::ArmLeft, BodyPart::ArmRight, wristZ, b.mesh);
    double legDepth = deepestInside(legs, BodyPart::LegLeft, BodyPart::LegRight, midThighZ, b.mesh);
    std::printf(
        "deepest left-hand vertex inside the right hand %.1f mm; left-leg vertex inside the right leg %.1f mm\n",
        handDepth * 1e3, legDepth * 1e3);
    EXPECT_LT(handDepth, 0.005) << "the hands touch without passing through each other";
    EXPECT_LT(legDepth, 0.005) << "the knees touch without passing through each other";
    EXPECT_LT(handGap, 0.02) << "the hands meet";
    EXPECT_LT(legGap, 0.012) << "the knees touch (within a vertex spacing)";
    EXPECT_GT(standardLegGap, 0.05);
}
