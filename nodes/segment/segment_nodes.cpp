// segment.skeleton and segment.body: curve skeleton, body parts, stick figure, trunk frame.
#include "nodes/vdb/context_progress.h"
#include "nodes/register.h"
#include "nodes/segment/body_segmentation.h"
#include "nodes/segment/frame_table.h"
#include "nodes/segment/jmapt_skeleton.h"
#include "nodes/segment/mcf_skeleton.h"
#include "nodes/values/graph_value.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/mesh_value.h"
#include "nodes/values/table_value.h"

#include "graph/node.h"
#include "vdb/area_projection.h"

#include <fmt/format.h>

#include <cmath>

namespace soma::nodes {

namespace {

void declareMcfSkeleton(graph::NodeBuilder& b) {
    b.doc("Curve skeleton of a watertight body by CGAL's mean curvature flow (Tagliasacchi et al. 2012): "
          "branches between junctions and leaves, node scalar `radius` (m).")
        .version(1)
        .interface("skeleton")
        .compute([](ComputeContext& ctx) {
            const io::Mesh& mesh = ctx.input<MeshValue>("mesh")->mesh();
            segment::SkeletonOptions options;
            options.qualitySpeedTradeoff = ctx.params().number("quality_speed_tradeoff");
            options.mediallyCentered = ctx.params().boolean("medially_centered");
            ctx.progress(0.0, "mean curvature flow");
            asNodeError<std::invalid_argument>([&] {
                ctx.setOutput("skeleton", std::make_shared<GraphValue>(segment::meanCurvatureSkeleton(mesh, options)));
            });
        });
    b.input("mesh", "Mesh").doc("closed triangle mesh, metres");
    b.output("skeleton", "Graph").doc("curve skeleton: polylines between junctions and leaves");
    b.number("quality_speed_tradeoff", 0.1).range(0.01, 10).doc("CGAL w_H: larger is faster and less smooth");
    b.boolean("medially_centered", true).doc("pull the skeleton onto the medial axis (slower)");
}

void declareJmaptSkeleton(graph::NodeBuilder& b) {
    b.doc(
         "Curve skeleton from the area projection transform: centerlines of the MAPT's tubular parts (Frangi "
         "vesselness over its scales) joined into one tree by minimal paths under (JMAPT mapped to [floor, 1])^2, "
         "then TEASAR branches to what lies over two tube radii from it (head, hands, feet); node scalar `radius` (m).")
        .version(3) // 3: voxel 1 cm, radii from 2 cm; history: docs/CHANGES.md
        .interface("skeleton")
        .compute([](ComputeContext& ctx) {
            const io::Mesh& mesh = ctx.input<MeshValue>("mesh")->mesh();
            segment::JmaptSkeletonOptions o;
            o.voxel = ctx.params().number("voxel");
            o.minRadius = ctx.params().number("min_radius"), o.maxRadius = ctx.params().number("max_radius");
            o.radiusStep = ctx.params().number("radius_step");
            o.speedFloor = ctx.params().number("floor");
            o.lines.threshold = ctx.params().number("threshold");
            ContextProgress progress(ctx, 0.0, 1.0, "jmapt skeleton");
            segment::JmaptSkeleton s;
            try {
                s = segment::jmaptSkeleton(mesh, o, &progress);
            } catch (const vdb::Interrupted&) {
                throw graph::NodeError("cancelled");
            } catch (const std::invalid_argument& e) {
                throw graph::NodeError(e.what());
            }
            if (s.leftOut)
                ctx.warn(
                    fmt::format("{} of {} centerlines could not be joined to the tree (left out)", s.leftOut, s.lines));
            ctx.setOutput("skeleton", std::make_shared<GraphValue>(std::move(s.graph)));
        });
    b.input("mesh", "Mesh").doc("closed triangle mesh, metres, outward facing");
    b.output("skeleton", "Graph").doc("curve skeleton: centerlines and the paths joining them, node scalar radius (m)");
    const segment::JmaptSkeletonOptions d;
    b.number("voxel", d.voxel).range(0.002, 0.1).unit("m").doc("the MAPT's voxel");
    b.number("min_radius", d.minRadius).range(0.005, 1.0).unit("m").doc("the MAPT's smallest radius");
    b.number("max_radius", d.maxRadius).range(0.005, 2.0).unit("m").doc("the MAPT's largest radius");
    b.number("radius_step", d.radiusStep).range(0.001, 0.5).unit("m").doc("step between the MAPT's radii");
    b.number("threshold", d.lines.threshold)
        .range(0.0, 1.0)
        .doc("centerline voxels have at least this fraction of the largest vesselness");
    b.number("floor", d.speedFloor).range(1e-6, 0.5).doc("the joins' lowest mapped JMAPT before squaring");
}

void declareBody(graph::NodeBuilder& b) {
    b.doc("Head, trunk, arms and legs of a standing body from its horizontal sections (robust to touching "
          "arms and legs), the stick figure, landmarks and the trunk axis with AP and transverse directions. "
          "Fails on non-bodies; flags doubtful results (frame.reliable = 0) with reasons.")
        .version(50) // 50: a trunk twisted above its legs is segmented across its shoulders; history: docs/CHANGES.md
        .compute([](ComputeContext& ctx) {
            const io::Mesh& mesh = ctx.input<MeshValue>("mesh")->mesh();
            segment::SegmentationOptions options;
            options.step = ctx.params().number("step") / 1000;
            options.progress = [&](double f, const std::string& what) { ctx.progress(f, what); };
            if (ctx.hasInput("floor")) {
                try {
                    options.floorHeight = segment::floorHeightFromCleanReport(ctx.input<TableValue>("floor")->table());
                } catch (const std::invalid_argument& e) {
                    throw graph::NodeError(std::string("input 'floor': ") + e.what());
                }
                if (std::isnan(options.floorHeight))
                    ctx.warn("clean.scan found no floor: stature from the body's lowest point");
            }
            segment::BodySegmentation body;
            try {
                body = segment::segmentBody(mesh, options);
            } catch (const segment::SegmentationError& e) {
                throw graph::NodeError(std::string("not a segmentable standing body: ") + e.what());
            }
            for (const auto& issue : body.issues) ctx.warn(issue);
            io::Mesh labelled = mesh;
            labelled.labels = body.labels;
            ctx.setOutput("segments", std::make_shared<MeshValue>(std::move(labelled)));
            ctx.setOutput("stick", std::make_shared<GraphValue>(body.stickFigure));
            std::vector<NamedPoint> points;
            for (const auto& [name, p] : body.landmarks)
                points.push_back({name, {p.x(), p.y(), p.z()}, LandmarkSource::Automatic});
            ctx.setOutput("landmarks", std::make_shared<LandmarksValue>(std::move(points)));
            ctx.setOutput("frame", std::make_shared<TableValue>(
                                       withSubject(ctx.params().text("subject"), segment::frameTable(body))));
        });
    b.input("mesh", "Mesh").doc("watertight body, metres, z up, standing");
    b.input("floor", "Table")
        .optional()
        .doc("clean.scan's report: its floor plane is the stature's origin (absent: the lowest vertex)");
    b.output("segments", "Mesh")
        .doc("the mesh with per-vertex labels: 1 head, 2 trunk, 3/4 arm left/right, 5/6 leg left/right");
    b.output("stick", "Graph").doc("stick figure: spine, arms, legs");
    b.output("landmarks", "Landmarks").doc("crotch, axillae, shoulders, neck base, limb attachments, hands, feet (m)");
    b.output("frame", "Table")
        .doc("trunk axis, anterior and left directions, levels along the axis, reliability")
        .summary({"reliable", "issues"});
    b.number("step", 5).range(1, 20).unit("mm").doc("spacing of the horizontal sections");
    declareSubject(b);
}

} // namespace

void registerSegmentNodes(graph::Registries& r) {
    addFamily(r.nodes, "segment",
              {{"skeleton", declareMcfSkeleton}, {"jmapt_skeleton", declareJmaptSkeleton}, {"body", declareBody}});
}

} // namespace soma::nodes
