// fit.body's solver on source meshes: the built-in body (the template's own family: the solver must
// find its parameters), MakeHuman and SMPL bodies (other modellers: their landmarks are the
// independent truth), and what it refuses.
#include "nodes/fit/body_fit.h"

#include "hw/subjects/body.h"
#include "hw/subjects/mesh_subjects.h"
#include "graph/cache.h"
#include "graph/evaluator.h"
#include "graph/pipeline.h"
#include "io/mesh_io.h"
#include "nodes/register.h"
#include "nodes/segment/body_segmentation.h"
#include "nodes/stats/descriptive.h"
#include "nodes/values/landmarks_value.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

namespace soma::fit {
namespace {

namespace fs = std::filesystem;

struct Fitted {
    BodyFit fit;
    std::map<std::string, double> errorMm; ///< per true landmark the fit gave
};

/// segment.body's labels and frame on `subject`'s mesh, then the fit, then each true landmark's error.
Fitted fitSubject(const hw::Subject& subject, const BodyFitOptions& options = {}) {
    io::Mesh mesh = subject.mesh;
    const segment::BodySegmentation body = segment::segmentBody(mesh);
    mesh.labels = body.labels;
    Fitted f{fitBody(mesh, body.frame, {}, options), {}};
    for (const hw::Landmark& t : subject.landmarks)
        for (const FittedLandmark& l : f.fit.landmarks)
            if (l.name == t.name)
                f.errorMm[t.name] =
                    (l.position - Eigen::Vector3d(t.position[0], t.position[1], t.position[2])).norm() * 1e3;
    return f;
}

double quantile(const std::map<std::string, double>& errors, double q) {
    stats::Sample v(Eigen::Index(errors.size()));
    Eigen::Index i = 0;
    for (const auto& [name, e] : errors) v[i++] = e;
    return stats::quantile(v, q);
}

std::string listed(const std::map<std::string, double>& errors) {
    std::string s;
    for (const auto& [name, e] : errors) s += name + " " + std::to_string(int(std::lround(e))) + " mm; ";
    return s;
}

// The template's own family, another build and posture than its start (ANSUR means): the solver
// must recover the body. Measured: skin RMS 2.2 mm; chest and waist girth within 1%, hip 2.7%
// under (the obese belly and buttocks trade against the hip girth); landmark median and p90 below.
TEST(BodyFit, RecoversABuiltInBodysGirthsAndLandmarks) {
    const hw::BodyParameters truth = hw::bodyPreset("male-obese");
    const Fitted f = fitSubject(hw::makeBodySubject(truth, hw::posePreset("arms-relaxed"), {0.006, 3}));
    ASSERT_TRUE(f.fit.accepted) << f.fit.issues.front();
    EXPECT_EQ(f.fit.parameters.sex, hw::Sex::Male);
    EXPECT_NEAR(f.fit.parameters.chestGirth / truth.chestGirth, 1, 0.01);
    EXPECT_NEAR(f.fit.parameters.waistGirth / truth.waistGirth, 1, 0.01);
    EXPECT_NEAR(f.fit.parameters.hipGirth / truth.hipGirth, 1, 0.035);
    EXPECT_LT(f.fit.rms, 0.003);
    EXPECT_LT(quantile(f.errorMm, 0.5), 3) << listed(f.errorMm);
    EXPECT_LT(quantile(f.errorMm, 0.9), 8) << listed(f.errorMm);
}

// Another modeller's bodies, whose landmarks were chosen without the template (MakeHuman: skin
// vertices of its rest mesh, the lateral points of the elbow, wrist and ankle slices, the front of
// the knee slice, the highest point). The template cannot follow them closely: skin RMS 11.0 mm
// (female) and 12.2 mm (male), elbows 67-68 mm and wrists 27-29 mm off (the arm's proportions
// differ and an almost straight arm does not show where its elbow is), vertex, knees and ankles
// 0-18 mm. So the default fit refuses them, naming the residual; with the refusal lifted the
// errors stay as measured (the bounds: the measured figures plus a margin).
TEST(BodyFit, RefusesMakeHumanBodiesItCannotFollowAndSaysWhy) {
    const std::string data = hw::findSharedData();
    if (data.empty()) GTEST_SKIP() << "../shared/data absent";
    const hw::Subject subject = hw::makeHumanSubject(data, {0, 0.5, 0.5}, "standard");
    const Fitted refused = fitSubject(subject);
    EXPECT_FALSE(refused.fit.accepted);
    ASSERT_FALSE(refused.fit.issues.empty());
    EXPECT_NE(refused.fit.issues.front().find("skin residual RMS"), std::string::npos) << refused.fit.issues.front();
    BodyFitOptions lenient;
    lenient.maxRms = 0.02;
    const Fitted f = fitSubject(subject, lenient);
    ASSERT_TRUE(f.fit.accepted);
    EXPECT_LT(f.fit.rms, 0.013);
    for (const char* name : {"vertex", "knee_l", "knee_r", "ankle_l", "ankle_r"})
        EXPECT_LT(f.errorMm.at(name), 25) << name << ": " << listed(f.errorMm);
    EXPECT_LT(quantile(f.errorMm, 0.5), 35) << listed(f.errorMm);
}

/// A standing cylinder, 1.7 m tall, labelled head, trunk and legs by height: no body.
io::Mesh labelledCylinder() {
    io::Mesh cylinder;
    const int rings = 60, around = 48;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j < around; ++j) {
            const double a = 2 * 3.14159265358979 * j / around;
            cylinder.positions.push_back({float(0.25 * std::cos(a)), float(0.2 * std::sin(a)), float(1.7 * i / rings)});
            cylinder.labels.push_back(i > 50 ? 1 : i > 25 ? 2 : j < around / 2 ? 6 : 5);
        }
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < around; ++j) {
            const std::uint32_t a = i * around + j, b = i * around + (j + 1) % around;
            cylinder.triangles.push_back({a, b, a + around}), cylinder.triangles.push_back({b, b + around, a + around});
        }
    return cylinder;
}

/// Upright at the origin, facing +y, 1.7 m tall.
segment::TrunkFrame upright() {
    segment::TrunkFrame f;
    f.origin = {0, 0, 0.8}, f.axis = Eigen::Vector3d::UnitZ(), f.anterior = Eigen::Vector3d::UnitY();
    f.left = -Eigen::Vector3d::UnitX(), f.stature = 1.7;
    return f;
}

// A standing cylinder is no body: the template cannot follow it, and the fit says by how much.
TEST(BodyFit, RefusesAShapeTheTemplateCannotFollow) {
    BodyFitOptions o;
    o.iterations = 5;
    const BodyFit f = fitBody(labelledCylinder(), upright(), {}, o);
    EXPECT_FALSE(f.accepted);
    ASSERT_FALSE(f.issues.empty());
    EXPECT_NE(f.issues.front().find("does not fit"), std::string::npos) << f.issues.front();
    EXPECT_GT(f.rms, o.maxRms);
    for (const FittedLandmark& l : f.landmarks) {
        EXPECT_EQ(l.confidence, 0) << l.name;
        EXPECT_TRUE(l.withheld) << l.name;
    }
}

// Through the graph: fit.body fails naming the residual (refused: fail, the default), or gives no
// landmark with a warning (refused: empty, where its landmarks are only stand-ins).
TEST(BodyFitNode, ARefusedFitFailsOrGivesNoLandmarkAsAsked) {
    const fs::path dir = fs::temp_directory_path() / "soma_fit_node";
    fs::remove_all(dir);
    fs::create_directories(dir);
    io::writeMesh((dir / "cylinder.ply").string(), labelledCylinder());
    std::ofstream(dir / "frame.csv")
        << "origin_x [m],origin_y [m],origin_z [m],axis_x,axis_y,axis_z,anterior_x,anterior_y,"
           "anterior_z,left_x,left_y,left_z,crotch [m],axilla [m],shoulder [m],neck [m],"
           "lateral_half_width [m],stature [m],reliable\n"
           "0,0,0.8,0,0,1,0,1,0,-1,0,0,0,0.45,0.55,0.6,0.2,1.7,1\n";
    graph::Registries registries;
    nodes::registerAll(registries);
    auto run = [&](const std::string& refused) {
        const std::string yaml =
            "pipeline: p\nnodes:\n"
            "  mesh: {type: io.read_mesh, params: {path: '" +
            (dir / "cylinder.ply").string() +
            "', units: m, up: z}}\n"
            "  frame: {type: io.read_table, params: {path: '" +
            (dir / "frame.csv").string() +
            "'}}\n"
            "  fit: {type: fit.body, in: {mesh: mesh.mesh, frame: frame.table}, params: {iterations: 3, "
            "refused: " +
            refused + "}}\noutputs: [fit.landmarks, fit.report]\n";
        graph::Pipeline p = graph::parsePipeline(yaml, "p.yaml", dir, registries.nodes);
        graph::DiskCache disk(dir / ("cache-" + refused));
        graph::MemoryCache memory(1 << 20);
        graph::FileHashes files;
        graph::Evaluator evaluator(p, registries.values, &disk, &memory, files);
        return evaluator.run({});
    };
    const graph::RunResult failed = run("fail");
    EXPECT_FALSE(failed.ok);
    EXPECT_NE(failed.error.find("skin residual RMS"), std::string::npos) << failed.error;
    const graph::RunResult empty = run("empty");
    ASSERT_TRUE(empty.ok) << empty.error;
    EXPECT_TRUE(graph::valueAs<nodes::LandmarksValue>(empty.values.at("fit.landmarks"))->points().empty());
}

TEST(BodyFit, BadInputIsNamed) {
    const segment::TrunkFrame frame = upright();
    io::Mesh empty;
    EXPECT_THROW(fitBody(empty, frame), std::invalid_argument);
    io::Mesh unlabelled;
    unlabelled.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    unlabelled.triangles = {{0, 1, 2}};
    try {
        fitBody(unlabelled, frame);
        FAIL() << "a mesh without labels was fitted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("labels"), std::string::npos) << e.what();
    }
    unlabelled.labels = {2, 2, 2};
    try {
        fitBody(unlabelled, frame);
        FAIL() << "one triangle was fitted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("at least 100"), std::string::npos) << e.what();
    }
    segment::TrunkFrame tiny = frame;
    tiny.stature = 0.3;
    EXPECT_THROW(fitBody(unlabelled, tiny), std::invalid_argument);
}

} // namespace
} // namespace soma::fit
