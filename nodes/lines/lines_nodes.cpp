// lines.vesselness: Frangi vesselness of the MAPT at each scale (or of the JMAPT), max over scales.
#include "nodes/register.h"
#include "nodes/values/grid_stack_value.h"
#include "nodes/values/grid_value.h"

#include "vdb/vesselness.h"

namespace soma::nodes {

using graph::ComputeContext;
using graph::NodeBuilder;
using graph::NodeError;

namespace {

void declareVesselness(NodeBuilder& b) {
    b.doc("Frangi vesselness (bright tubes) from the Hessian of the MAPT at each scale, max over scales, with the tube direction.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            auto stack = ctx.input<GridStackValue>("mapt");
            std::vector<openvdb::FloatGrid::ConstPtr> grids;
            if (ctx.params().text("map") == "jmapt") {
                if (!stack->jmapt()) throw NodeError("the stack has no jmapt grid");
                grids.push_back(stack->jmapt());
            } else {
                for (const auto& s : stack->scales()) grids.push_back(s.grid);
                if (grids.empty()) throw NodeError("the stack keeps no scale grids: set keep_scales on apt.multiscale or map=jmapt");
            }
            vdb::VesselnessSettings settings;
            settings.alpha = ctx.params().number("alpha");
            settings.beta = ctx.params().number("beta");
            openvdb::FloatGrid::Ptr best;
            openvdb::Vec3SGrid::Ptr direction;
            for (std::size_t i = 0; i < grids.size(); ++i) {
                ctx.progress(double(i) / grids.size(), "vesselness");
                vdb::Vesselness<openvdb::FloatGrid> v = vdb::frangiVesselness(*grids[i], settings);
                if (!best) {
                    best = v.vesselness;
                    direction = v.direction;
                    continue;
                }
                // Per voxel, keep the scale where the tube is most tube-like.
                auto bacc = best->getAccessor();
                auto dacc = direction->getAccessor();
                auto vdir = v.direction->getConstAccessor();
                for (auto it = v.vesselness->cbeginValueOn(); it; ++it) {
                    if (*it <= bacc.getValue(it.getCoord())) continue;
                    bacc.setValue(it.getCoord(), *it);
                    dacc.setValue(it.getCoord(), vdir.getValue(it.getCoord()));
                }
            }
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

} // namespace

void registerLinesNodes(graph::Registries& r) { r.nodes.add("lines.vesselness", declareVesselness); }

} // namespace soma::nodes
