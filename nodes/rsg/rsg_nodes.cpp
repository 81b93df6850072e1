// rsg.build (radial symmetry graphs joining CASS points along maximal symmetry), rsg.clean (the
// graph's longest, least symmetric paths pruned) and rsg.label (labels carried from a template).
#include "geometry/vec3.h"
#include "nodes/fastmarch/fastmarch_params.h"
#include "nodes/register.h"
#include "nodes/rsg/rsg_label.h"
#include "nodes/values/graph_value.h"
#include "nodes/values/grid_stack_value.h"
#include "nodes/values/points_value.h"
#include "nodes/vdb/context_progress.h"

#include "vdb/fast_marching.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace soma::nodes {

using openvdb::Vec3d;

namespace {

/// The graph node of CASS point `i`.
std::string cassName(std::size_t i) { return fmt::format("cass{}", i); }

void declareBuild(NodeBuilder& b) {
    b.doc("Radial symmetry graph: every CASS point joined to every other by the minimal path under speed "
          "(JMAPT mapped to [floor, 1])^2; node scalar 'scale' is the SMAPT along each path.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            auto stack = ctx.input<GridStackValue>("stack");
            if (!stack->jmapt()) throw NodeError("the stack has no jmapt grid");
            const SalientPoints& cass = ctx.input<PointsValue>("points")->points();
            const std::vector<Vec3d> pts = positionsOf(cass);
            auto speed = vdb::symmetrySpeed(*stack->jmapt(), ctx.params().number("floor"));
            const double spacing =
                ctx.params().number("spacing") > 0.0 ? ctx.params().number("spacing") : speed->voxelSize()[0];
            ShapeGraph graph;
            graph.nodeScalars["scale"];
            graph.nodeScalars["jmapt"];
            auto jacc = stack->jmapt()->getConstAccessor();
            std::unique_ptr<openvdb::FloatGrid::ConstAccessor> sacc;
            if (stack->smapt())
                sacc = std::make_unique<openvdb::FloatGrid::ConstAccessor>(stack->smapt()->getConstAccessor());
            auto addNode = [&](const Vec3d& p, const std::string& name) {
                const std::uint32_t n = graph.addNode(geometry::toVec3f(p), name);
                const openvdb::Coord c = speed->transform().worldToIndexCellCentered(p);
                graph.nodeScalars["jmapt"][n] = jacc.getValue(c);
                graph.nodeScalars["scale"][n] = sacc ? sacc->getValue(c) : 0.f;
                return n;
            };
            for (std::size_t i = 0; i < pts.size(); ++i) addNode(pts[i], cassName(i));
            vdb::FastMarchingSettings fm;
            fm.order = orderParam(ctx);
            std::size_t failed = 0;
            for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
                ctx.progress(double(i) / pts.size(), "radial symmetry graph");
                vdb::FastMarchingSeeds seeds;
                seeds.points = {pts[i]};
                fm.stopPoints.assign(pts.begin() + i + 1, pts.end()); // no need to march past the last target
                ContextProgress progress(ctx, double(i) / pts.size(), double(i + 1) / pts.size(),
                                         "radial symmetry graph");
                openvdb::FloatGrid::Ptr time;
                try {
                    time = vdb::fastMarching(*speed, seeds, fm, &progress);
                } catch (const vdb::Interrupted&) {
                    throw NodeError("cancelled");
                } catch (const std::invalid_argument&) {
                    failed += pts.size() - i - 1; // the point lies outside the JMAPT support
                    continue;
                }
                for (std::size_t j = i + 1; j < pts.size(); ++j) {
                    vdb::MinimalPath path = vdb::minimalPath(*time, pts[j], {pts[i]});
                    if (!path.reachedSeed) {
                        ++failed;
                        continue;
                    }
                    std::vector<Vec3d> line = vdb::resamplePolyline(path.points, spacing);
                    std::reverse(line.begin(), line.end()); // from point i to point j
                    std::vector<std::uint32_t> nodes{static_cast<std::uint32_t>(i)};
                    for (std::size_t k = 1; k + 1 < line.size(); ++k) nodes.push_back(addNode(line[k], ""));
                    nodes.push_back(static_cast<std::uint32_t>(j));
                    graph.addPolyline(std::move(nodes), cassName(i) + "-" + cassName(j));
                }
            }
            if (failed)
                ctx.warn(fmt::format("{} pairs of points could not be joined (outside the JMAPT support)", failed));
            ctx.setOutput("graph", std::make_shared<GraphValue>(std::move(graph)));
        });
    b.input("points", "Points").doc("cass.extract's points (the graph's nodes)");
    b.input("stack", "GridStack").doc("the MAPT stack: its jmapt gives the speed, its smapt the scale along paths");
    b.output("graph", "Graph")
        .doc("nodes cass<i> then path nodes; one polyline cass<i>-cass<j> per pair; scalars scale (m), jmapt");
    b.number("floor", 0.001).range(1e-6, 0.5).doc("lowest mapped JMAPT (the thesis: 0.001) before squaring");
    b.choice("order", "second", {"first", "second"}).doc("fast marching order");
    b.number("spacing", 0.0).min(0.0).unit("m").doc("path node spacing; 0: one voxel");
}

/// Keeps only the polylines `keep` of `g`, with the nodes they use plus the first `fixedNodes`.
ShapeGraph subgraph(const ShapeGraph& g, const std::vector<std::size_t>& keep, std::size_t fixedNodes) {
    std::vector<long> remap(g.nodes.size(), -1);
    ShapeGraph out;
    for (const auto& [name, values] : g.nodeScalars) out.nodeScalars[name];
    auto use = [&](std::uint32_t n) {
        if (remap[n] < 0) {
            remap[n] = out.addNode(g.nodes[n], g.nodeNames.empty() ? std::string() : g.nodeNames[n]);
            for (const auto& [name, values] : g.nodeScalars) out.nodeScalars[name].back() = values[n];
        }
        return static_cast<std::uint32_t>(remap[n]);
    };
    for (std::size_t n = 0; n < std::min(fixedNodes, g.nodes.size()); ++n) use(static_cast<std::uint32_t>(n));
    for (std::size_t p : keep) {
        std::vector<std::uint32_t> line;
        for (std::uint32_t n : g.polylines[p]) line.push_back(use(n));
        out.addPolyline(std::move(line), g.polylineNames.empty() ? std::string() : g.polylineNames[p]);
    }
    return out;
}

void declareClean(NodeBuilder& b) {
    b.doc("Cleans a radial symmetry graph: drops every path that passes near a CASS point other than its two ends.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            const ShapeGraph& g = ctx.input<GraphValue>("graph")->graph();
            const SalientPoints& cass = ctx.input<PointsValue>("points")->points();
            const std::vector<Vec3d> pts = positionsOf(cass);
            const std::vector<double>* scale = cass.column("scale");
            const double factor = ctx.params().number("radius_factor"), minRadius = ctx.params().number("min_radius");
            auto nearestPoint = [&](const io::Vec3f& q) {
                std::size_t best = 0;
                double bestD = std::numeric_limits<double>::infinity();
                for (std::size_t i = 0; i < pts.size(); ++i) {
                    const double d = (pts[i] - geometry::toVec3d(q)).length();
                    if (d < bestD) bestD = d, best = i;
                }
                return best;
            };
            std::vector<std::size_t> keep;
            for (std::size_t p = 0; p < g.polylines.size(); ++p) {
                const auto& line = g.polylines[p];
                const std::size_t a = nearestPoint(g.nodes[line.front()]), z = nearestPoint(g.nodes[line.back()]);
                bool near = false;
                for (std::size_t k = 0; k < pts.size() && !near; ++k) {
                    if (k == a || k == z) continue;
                    const double radius = std::max(minRadius, factor * (scale ? (*scale)[k] : 0.0));
                    for (std::uint32_t n : line) {
                        const io::Vec3f& q = g.nodes[n];
                        if ((pts[k] - geometry::toVec3d(q)).length() < radius) {
                            near = true;
                            break;
                        }
                    }
                }
                if (!near) keep.push_back(p);
            }
            std::size_t fixed = 0; // the CASS nodes of rsg.build come first; keep them all
            while (fixed < g.nodes.size() && !g.nodeNames.empty() && g.nodeNames[fixed] == cassName(fixed)) ++fixed;
            ctx.setOutput("graph", std::make_shared<GraphValue>(subgraph(g, keep, fixed)));
        });
    b.input("graph", "Graph").doc("rsg.build's graph");
    b.input("points", "Points").doc("the CASS points the graph joins (column 'scale' sets each point's radius)");
    b.output("graph", "Graph").doc("the paths that pass near no third CASS point");
    b.number("radius_factor", 0.5).range(0.0, 4.0).doc("'near' means within this fraction of the third point's scale");
    b.number("min_radius", 0.0).min(0.0).unit("m").doc("lower bound of that distance (for points without a scale)");
}

void declareLabel(NodeBuilder& b) {
    b.doc("Semantic labels for CASS points by path voting: each path of the graph votes the labels of the ends of its "
          "nearest template path (equation (4): SMAPT scale difference at N points plus length difference).")
        .version(1)
        .compute([](ComputeContext& ctx) {
            const SalientPoints& templatePoints = ctx.input<PointsValue>("template_points")->points();
            if (templatePoints.labels.empty())
                throw NodeError("template_points has no label column: label the template first");
            SalientPoints points = ctx.input<PointsValue>("points")->points();
            rsg::LabelSettings s;
            s.samples = static_cast<std::size_t>(ctx.params().integer("samples"));
            s.lengthWeight = ctx.params().number("length_weight");
            std::vector<rsg::SymmetryPath> templatePaths, paths;
            asNodeError<std::invalid_argument>([&] {
                templatePaths = rsg::symmetryPaths(ctx.input<GraphValue>("template_graph")->graph(), s.samples);
                paths = rsg::symmetryPaths(ctx.input<GraphValue>("graph")->graph(), s.samples);
            });
            if (templatePaths.empty()) throw NodeError("template_graph has no paths");
            const std::vector<rsg::PointLabel> labels =
                rsg::labelByPathVoting(templatePaths, templatePoints.labels, paths, points.size(), s);
            std::vector<double> confidence, votes;
            points.labels.clear();
            for (const char* name : {"label_confidence", "label_votes"}) { // relabelling replaces the old columns
                auto it = std::find(points.columnNames.begin(), points.columnNames.end(), name);
                if (it == points.columnNames.end()) continue;
                points.columns.erase(points.columns.begin() + (it - points.columnNames.begin()));
                points.columnNames.erase(it);
            }
            std::size_t unlabelled = 0;
            for (const rsg::PointLabel& l : labels) {
                points.labels.push_back(l.label);
                confidence.push_back(l.confidence);
                votes.push_back(double(l.votes));
                unlabelled += l.label.empty();
            }
            points.addColumn("label_confidence", std::move(confidence));
            points.addColumn("label_votes", std::move(votes));
            if (unlabelled)
                ctx.warn(fmt::format("{} of {} points got no vote (no path ends there)", unlabelled, points.size()));
            ctx.setOutput("points", std::make_shared<PointsValue>(std::move(points)));
        });
    b.input("template_points", "Points")
        .doc("the template's CASS points with a label per point (non-unique: 'arm' on both arms)");
    b.input("template_graph", "Graph").doc("the template's radial symmetry graph (rsg.build on template_points)");
    b.input("points", "Points").doc("the new shape's CASS points");
    b.input("graph", "Graph").doc("the new shape's radial symmetry graph (rsg.build on points)");
    b.output("points", "Points")
        .doc("the new points with labels and columns label_confidence (top votes / all votes) and label_votes");
    b.integer("samples", 10).range(1, 1000).doc("N of equation (4): evenly spaced scale samples along each path");
    b.number("length_weight", 1.0)
        .range(0.0, 1000.0)
        .doc("alpha of equation (4): weight of the path-length difference");
}

} // namespace

void registerRsgNodes(graph::Registries& r) {
    addFamily(r.nodes, "rsg", {{"build", declareBuild}, {"clean", declareClean}, {"label", declareLabel}});
}

} // namespace soma::nodes
