// fit.body: the graph side of nodes/fit (the solver is body_fit.h).
#include "nodes/register.h"
#include "nodes/fit/body_fit.h"
#include "nodes/segment/frame_table.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/mesh_value.h"
#include "nodes/values/table_value.h"

#include <fmt/format.h>

#include <cmath>

namespace soma::nodes {
namespace {

segment::TrunkFrame trunkFrame(const Table& table) {
    try {
        return segment::frameFromTable(table);
    } catch (const std::exception& e) {
        throw graph::NodeError(std::string("input 'frame': expected segment.body's frame table: ") + e.what());
    }
}

Table qualityTable(const fit::BodyFit& f) {
    Table t;
    std::vector<std::string> regions;
    std::vector<double> samples, mean, p95, max;
    for (const fit::RegionResidual& r : f.residuals)
        regions.push_back(r.region), samples.push_back(double(r.samples)), mean.push_back(r.mean * 1e3),
            p95.push_back(r.p95 * 1e3), max.push_back(r.max * 1e3);
    t.addText("region", regions)
        .addNumbers("samples", "", samples)
        .addNumbers("mean", "mm", mean)
        .addNumbers("p95", "mm", p95)
        .addNumbers("max", "mm", max);
    return t;
}

Table parameterTable(const fit::BodyFit& f) {
    const hw::BodyParameters& b = f.parameters;
    const hw::Pose& q = f.pose;
    Table t;
    t.addText("sex", {b.sex == hw::Sex::Male ? "male" : "female"});
    for (const auto& [name, value] :
         std::vector<std::pair<const char*, double>>{{"stature", b.stature},
                                                     {"chest_girth", b.chestGirth},
                                                     {"waist_girth", b.waistGirth},
                                                     {"hip_girth", b.hipGirth},
                                                     {"shoulder_breadth", b.shoulderBreadth},
                                                     {"upper_arm_length", b.upperArmLength},
                                                     {"forearm_length", b.forearmLength},
                                                     {"crotch_height", b.crotchHeight},
                                                     {"thigh_girth", b.thighGirth},
                                                     {"calf_girth", b.calfGirth},
                                                     {"upper_arm_girth", b.upperArmGirth},
                                                     {"forearm_girth", b.forearmGirth},
                                                     {"neck_girth", b.neckGirth}})
        t.addNumbers(name, "mm", {value * 1e3});
    t.addNumbers("adiposity", "", {b.adiposity})
        .addNumbers("shoulder_abduction", "deg", {q.shoulderAbductionDeg})
        .addNumbers("shoulder_flexion", "deg", {q.shoulderFlexionDeg})
        .addNumbers("elbow_flexion", "deg", {q.elbowFlexionDeg})
        .addNumbers("hip_abduction", "deg", {q.hipAbductionDeg})
        .addNumbers("iterations", "", {double(f.iterations)})
        .addNumbers("seconds", "s", {f.seconds})
        .addNumbers("skin_rms", "mm", {f.rms * 1e3})
        .addNumbers("accepted", "", {f.accepted ? 1.0 : 0.0});
    std::string issues;
    for (const std::string& i : f.issues) issues += (issues.empty() ? "" : "; ") + i;
    t.addText("issues", {issues});
    return t;
}

/// fit.body's compute: the fit, then its landmarks (withheld ones left out), report, quality and parameters.
void computeBody(ComputeContext& ctx) {
    const io::Mesh& mesh = ctx.input<MeshValue>("mesh")->mesh();
    const segment::TrunkFrame frame = trunkFrame(ctx.input<TableValue>("frame")->table());
    fit::ScanLandmarks automatic;
    if (ctx.hasInput("automatic"))
        for (const NamedPoint& p : ctx.input<LandmarksValue>("automatic")->points())
            automatic[p.name] = Eigen::Vector3d(p.position[0], p.position[1], p.position[2]);
    fit::BodyFitOptions o;
    o.samples = int(ctx.params().integer("samples"));
    o.iterations = int(ctx.params().integer("iterations"));
    o.maxRms = ctx.params().number("max_rms") / 1e3;
    o.minConfidence = ctx.params().number("min_confidence");
    o.maxSkinGap = ctx.params().number("max_skin_gap") / 1e3;
    o.progress = [&](double f, const std::string& what) { ctx.progress(f, what); };
    const fit::BodyFit f = asNodeError<std::invalid_argument>([&] { return fit::fitBody(mesh, frame, automatic, o); });
    if (!f.accepted && ctx.params().text("refused") == "fail")
        throw graph::NodeError(f.issues.front() + "; no landmark is given");
    if (!f.accepted) ctx.warn(f.issues.front() + "; no landmark is given");
    std::vector<NamedPoint> points;
    std::vector<std::string> names, status;
    std::vector<double> gap, local, confidence;
    for (const fit::FittedLandmark& l : f.landmarks) {
        if (!l.withheld)
            points.push_back({l.name, {l.position.x(), l.position.y(), l.position.z()}, LandmarkSource::Fitted});
        else if (f.accepted) // a refused fit said why once, above
            ctx.warn(fmt::format("landmark '{}' withheld: the template does not follow the skin there "
                                 "(residual {:.1f} mm within 5 cm, {:.0f} mm from the scan)",
                                 l.name, l.localRms * 1e3, l.gap * 1e3));
        names.push_back(l.name), gap.push_back(l.gap * 1e3), local.push_back(l.localRms * 1e3),
            confidence.push_back(l.confidence);
        status.push_back(!l.withheld   ? std::string("given")
                         : !f.accepted ? std::string("withheld: the fit is refused")
                         : l.confidence < o.minConfidence
                             ? fmt::format("withheld: confidence below {}", o.minConfidence)
                             : fmt::format("withheld: {:.0f} mm from measured skin (at most {:.0f})", l.gap * 1e3,
                                           o.maxSkinGap * 1e3));
    }
    Table report;
    report.addText("landmark", names)
        .addText("status", status)
        .addNumbers("template_gap", "mm", gap)
        .addNumbers("local_rms", "mm", local)
        .addNumbers("confidence", "", confidence);
    const std::string subject = ctx.params().text("subject");
    ctx.setOutput("landmarks", std::make_shared<LandmarksValue>(std::move(points)));
    ctx.setOutput("report", std::make_shared<TableValue>(withSubject(subject, report)));
    ctx.setOutput("quality", std::make_shared<TableValue>(withSubject(subject, qualityTable(f))));
    ctx.setOutput("parameters", std::make_shared<TableValue>(withSubject(subject, parameterTable(f))));
}

void declareBody(NodeBuilder& b) {
    b.doc("Fits the built-in parametric body (girths, breadths, lengths, adiposity, limb angles, placement) to a "
          "segmented scan's measured skin and carries its Table 1 landmarks onto the scan, each with a confidence. "
          "Refuses a scan the template does not fit, naming the residual.")
        .version(1)
        .compute(computeBody);
    b.input("mesh", "Mesh")
        .doc("segment.body's labelled mesh, metres; a per-vertex scalar 'measured' (0: hole fill) is honoured");
    b.input("frame", "Table").doc("segment.body's frame: trunk axis, anterior, left, stature");
    b.input("automatic", "Landmarks")
        .optional()
        .doc("segment.body's landmarks: the start's arm reach and abduction (shoulders, hands) and crotch height");
    b.output("landmarks", "Landmarks").doc("the template's Table 1 landmarks on the scan's surface, source fitted");
    b.output("report", "Table")
        .doc("per landmark: given or withheld, gap from the template to the scan (mm), skin residual RMS within 5 cm "
             "(mm), confidence");
    b.output("quality", "Table").doc("skin residuals (mm): mean, p95, max, all and per body part");
    b.output("parameters", "Table")
        .doc("the fitted sex, anthropometry (mm), adiposity, limb angles (deg), iterations, seconds")
        .summary({"sex", "stature", "chest_girth", "waist_girth", "hip_girth", "shoulder_abduction"});
    b.integer("samples", 1500).range(200, 20000).doc("measured skin points the residuals are taken at");
    b.integer("iterations", 30).range(1, 200).doc("Levenberg-Marquardt iterations at most, per sex");
    b.number("max_rms", 6).range(1, 100).unit("mm").doc("skin residual RMS beyond which the fit is refused");
    b.choice("refused", "fail", {"fail", "empty"})
        .doc("a template that does not fit: fail (naming the residual), or give no landmarks with a warning (where "
             "they are only stand-ins, as in landmarks.label's fitted input)");
    b.number("min_confidence", 0.5)
        .range(0, 1)
        .doc("landmarks of lower confidence (exp(-r^2 / (2 x (8 mm)^2)), r: skin residual RMS within 5 cm) are "
             "withheld");
    b.number("max_skin_gap", 20)
        .range(1, 500)
        .unit("mm")
        .doc("landmarks whose template point lies farther from measured skin are withheld");
    declareSubject(b);
}

} // namespace

void registerFitNodes(graph::Registries& r) { addFamily(r.nodes, "fit", {{"body", declareBody}}); }

} // namespace soma::nodes
