// fastmarch.solve (arrival times under a speed map) and fastmarch.paths (minimal paths to targets).
#include "nodes/vdb/context_progress.h"
#include "geometry/vec3.h"
#include "nodes/fastmarch/fastmarch_params.h"
#include "nodes/register.h"
#include "nodes/values/graph_value.h"
#include "nodes/values/grid_stack_value.h"
#include "nodes/values/grid_value.h"
#include "nodes/values/points_value.h"

#include "vdb/fast_marching.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace soma::nodes {

using openvdb::Vec3d;

namespace {

void declareSolve(NodeBuilder& b) {
    b.doc("Arrival time of a front from seeds with a speed map (eikonal |grad T| = 1/F), fast marching on the sparse "
          "grid.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            auto speed = ctx.input<GridValue>("speed")->floatGrid();
            vdb::FastMarchingSeeds seeds;
            if (ctx.hasInput("seeds")) seeds.points = positionsOf(ctx.input<PointsValue>("seeds")->points());
            if (ctx.hasInput("region")) {
                auto region = openvdb::MaskGrid::create();
                region->tree().topologyUnion(ctx.input<GridValue>("region")->floatGrid()->tree());
                seeds.region = region;
            }
            if (seeds.points.empty() && !seeds.region) throw NodeError("connect 'seeds' (points) or 'region' (a grid)");
            vdb::FastMarchingSettings s;
            s.order = orderParam(ctx);
            const double maxTime = ctx.params().number("max_time");
            if (maxTime > 0.0) s.maxTime = maxTime;
            s.seedRadiusVoxels = ctx.params().number("seed_radius");
            ContextProgress progress(ctx, 0.0, 1.0, "fast marching");
            openvdb::FloatGrid::Ptr time;
            try {
                time = vdb::fastMarching(*speed, seeds, s, &progress);
            } catch (const vdb::Interrupted&) {
                throw NodeError("cancelled");
            } catch (const std::invalid_argument& e) {
                throw NodeError(e.what());
            }
            stampProvenance(*time, ctx);
            ctx.setOutput("time", std::make_shared<GridValue>(time));
        });
    b.input("speed", "Grid").doc("float grid: speed > 0 on the active voxels that form the domain (m per time unit)");
    b.input("seeds", "Points").optional().doc("start points (T = 0, sub-voxel)");
    b.input("region", "Grid").optional().doc("start region: its active voxels (same index space as speed)");
    b.output("time", "Grid").doc("'arrival_time', active where reached, background +inf");
    b.choice("order", "second", {"first", "second"}).doc("finite-difference order of the upwind scheme");
    b.number("max_time", 0.0).min(0.0).doc("stop beyond this arrival time; 0: march over the whole domain");
    b.number("seed_radius", 3.0)
        .range(0.0, 16.0)
        .unit("voxels")
        .doc("voxels this close to a seed point start at their exact time");
}

void declarePaths(NodeBuilder& b) {
    b.doc("Minimal paths from target points back to the seeds by sub-voxel descent on an arrival time.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            auto time = ctx.input<GridValue>("time")->floatGrid();
            const std::vector<Vec3d> targets = positionsOf(ctx.input<PointsValue>("targets")->points());
            std::vector<Vec3d> seeds;
            if (ctx.hasInput("seeds")) seeds = positionsOf(ctx.input<PointsValue>("seeds")->points());
            vdb::MinimalPathSettings s;
            s.stepVoxels = ctx.params().number("step");
            double spacing = ctx.params().number("spacing");
            if (spacing <= 0.0) spacing = time->voxelSize()[0];
            ShapeGraph graph;
            graph.nodeScalars["time"];
            auto acc = time->getConstAccessor();
            for (std::size_t t = 0; t < targets.size(); ++t) {
                ctx.progress(double(t) / targets.size(), "minimal paths");
                vdb::MinimalPath path = vdb::minimalPath(*time, targets[t], seeds, s);
                if (!path.reachedSeed) {
                    ctx.warn(fmt::format("target {} was not reached or its descent stalled", t));
                    continue;
                }
                std::vector<std::uint32_t> line;
                for (const Vec3d& p : vdb::resamplePolyline(path.points, spacing)) {
                    line.push_back(graph.addNode(geometry::toVec3f(p)));
                    graph.nodeScalars["time"].back() = acc.getValue(time->transform().worldToIndexCellCentered(p));
                }
                if (line.size() >= 2) graph.addPolyline(std::move(line), fmt::format("path{}", t));
            }
            ctx.setOutput("paths", std::make_shared<GraphValue>(std::move(graph)));
        });
    b.input("time", "Grid").doc("fastmarch.solve's arrival time");
    b.input("targets", "Points").doc("where each path starts");
    b.input("seeds", "Points").optional().doc("the seed points (paths end there); without them paths end where T = 0");
    b.output("paths", "Graph").doc("one polyline per reached target, target to seed, node scalar 'time'");
    b.number("step", 0.25).range(0.01, 1.0).unit("voxels").doc("descent step");
    b.number("spacing", 0.0).min(0.0).unit("m").doc("resampling of the paths; 0: one voxel");
}

} // namespace

void registerFastMarchingNodes(graph::Registries& r) {
    addFamily(r.nodes, "fastmarch", {{"solve", declareSolve}, {"paths", declarePaths}});
}

} // namespace soma::nodes
