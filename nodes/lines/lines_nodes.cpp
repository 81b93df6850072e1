// lines.vesselness: Frangi vesselness of the MAPT at each scale (or of the JMAPT), max over scales.
#include "nodes/vdb/context_progress.h"
#include "nodes/lines/centerlines.h"
#include "geometry/vec3.h"
#include "nodes/register.h"
#include "nodes/values/graph_value.h"
#include "nodes/values/grid_stack_value.h"
#include "nodes/values/grid_value.h"

#include "vdb/vesselness.h"

#include <fmt/format.h>

namespace soma::nodes {

namespace {

void declareVesselness(NodeBuilder& b) {
    b.doc("Frangi vesselness (bright tubes) from the Hessian of the MAPT at each scale, max over scales, with the tube "
          "direction.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            auto stack = ctx.input<GridStackValue>("mapt");
            std::vector<openvdb::FloatGrid::ConstPtr> grids;
            if (ctx.params().text("map") == "jmapt") {
                if (!stack->jmapt()) throw NodeError("the stack has no jmapt grid");
                grids.push_back(stack->jmapt());
            } else {
                for (const auto& s : stack->scales()) grids.push_back(s.grid);
                if (grids.empty())
                    throw NodeError("the stack keeps no scale grids: set keep_scales on apt.multiscale or map=jmapt");
            }
            vdb::VesselnessSettings settings;
            settings.alpha = ctx.params().number("alpha");
            settings.beta = ctx.params().number("beta");
            ContextProgress progress(ctx, 0.0, 1.0, "vesselness");
            vdb::Vesselness<openvdb::FloatGrid> v;
            try {
                v = vdb::multiscaleVesselness(grids, settings, &progress);
            } catch (const vdb::Interrupted&) {
                throw NodeError("cancelled");
            }
            openvdb::FloatGrid::Ptr best = v.vesselness;
            openvdb::Vec3SGrid::Ptr direction = v.direction;
            best->setName("vesselness");
            stampProvenance(*best, ctx);
            stampProvenance(*direction, ctx);
            ctx.setOutput("vesselness", std::make_shared<GridValue>(best));
            ctx.setOutput("direction", std::make_shared<GridValue>(direction));
        });
    b.input("mapt", "GridStack").doc("apt.multiscale's stack");
    b.output("vesselness", "Grid").doc("'vesselness' in [0, 1], max over the scales");
    b.output("direction", "Grid").doc("'direction': unit tube direction (Vec3s) at the best scale");
    b.choice("map", "mapt", {"mapt", "jmapt"}).doc("the MAPT at every scale, or the JMAPT alone");
    b.number("alpha", 0.5).range(0.01, 10.0).doc("Frangi's alpha: sensitivity to plate vs line");
    b.number("beta", 0.5).range(0.01, 10.0).doc("Frangi's beta: sensitivity to blob vs line");
}

void declareCenterlines(NodeBuilder& b) {
    b.doc("Centerlines of tubular parts: regions of high vesselness and continuous direction, each joined end to end "
          "by the minimal path of fast marching with speed floor + (1 - floor) (V / Vmax)^power.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            auto vesselness = ctx.input<GridValue>("vesselness")->floatGrid();
            auto direction = openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(ctx.input<GridValue>("direction")->grid());
            if (!direction) throw NodeError("'direction' must be a Vec3s grid (lines.vesselness's direction)");
            lines::CenterlineSettings s;
            s.threshold = ctx.params().number("threshold");
            s.maxAngleDeg = ctx.params().number("max_angle");
            s.minRegionVoxels = static_cast<std::size_t>(ctx.params().integer("min_region"));
            s.speedFloor = ctx.params().number("floor");
            s.speedPower = ctx.params().number("power");
            s.minLength = ctx.params().number("min_length");
            s.tipFraction = ctx.params().number("tip_fraction");
            ContextProgress progress(ctx, 0.0, 1.0, "centerlines");
            std::vector<lines::Centerline> found;
            try {
                found = lines::extractCenterlines(*vesselness, *direction, s, &progress);
            } catch (const vdb::Interrupted&) {
                throw NodeError("cancelled");
            } catch (const std::invalid_argument& e) {
                throw NodeError(e.what());
            }
            ShapeGraph graph;
            graph.nodeScalars["vesselness"];
            std::size_t stalled = 0;
            for (std::size_t k = 0; k < found.size(); ++k) {
                stalled += !found[k].complete;
                std::vector<std::uint32_t> line;
                for (std::size_t i = 0; i < found[k].points.size(); ++i) {
                    const auto& p = found[k].points[i];
                    line.push_back(graph.addNode(geometry::toVec3f(p)));
                    graph.nodeScalars["vesselness"].back() = float(found[k].vesselness[i]);
                }
                graph.addPolyline(std::move(line), fmt::format("line{}", k));
            }
            if (stalled) ctx.warn(fmt::format("{} lines stopped short of their start end (descent stalled)", stalled));
            if (found.empty()) ctx.warn("no tubular region found: lower 'threshold'");
            ctx.setOutput("lines", std::make_shared<GraphValue>(std::move(graph)));
        });
    b.input("vesselness", "Grid").doc("lines.vesselness's vesselness (values in [0, 1])");
    b.input("direction", "Grid").doc("lines.vesselness's direction (Vec3s)");
    b.output("lines", "Graph")
        .doc("one polyline line<k> per region, longest first, nodes one voxel apart; node scalar vesselness");
    b.number("threshold", 0.2)
        .range(0.0, 1.0)
        .doc("region voxels have at least this fraction of the largest vesselness");
    b.number("max_angle", 30.0)
        .range(0.0, 90.0)
        .unit("deg")
        .doc("largest direction change between neighbouring voxels of one region");
    b.integer("min_region", 8).range(1, 1000000).unit("voxels").doc("smaller regions are dropped as noise");
    b.number("floor", 0.001).range(1e-6, 0.5).doc("speed where the vesselness is 0");
    b.number("power", 2.0).range(0.5, 8.0).doc("speed grows as (V / Vmax)^power");
    b.number("tip_fraction", 0.5)
        .range(0.0, 1.0)
        .doc("trim line ends whose vesselness is below this fraction of the line's median (blob-like tips)");
    b.number("min_length", 0.0).min(0.0).unit("m").doc("shorter lines are dropped");
}

} // namespace

void registerLinesNodes(graph::Registries& r) {
    addFamily(r.nodes, "lines", {{"vesselness", declareVesselness}, {"centerlines", declareCenterlines}});
}

} // namespace soma::nodes
