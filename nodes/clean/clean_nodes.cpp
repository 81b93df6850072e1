// clean.scan: a raw scan in, the cleaned mesh and a Table of what was removed out.
#include "nodes/clean/scan_cleaning.h"
#include "nodes/register.h"
#include "nodes/values/mesh_value.h"
#include "nodes/values/table_value.h"

#include <fmt/format.h>

namespace soma::nodes {

namespace {

clean::CleanOptions cleanOptions(const graph::Params& p) {
    clean::CleanOptions o;
    o.weldTolerance = p.number("weld_tolerance");
    o.needleRatio = p.number("needle_ratio");
    o.removeFloor = p.boolean("floor");
    o.floorSearchHeight = p.number("floor_search_height");
    o.floorTolerance = p.number("floor_tolerance");
    o.floorMaxTiltDeg = p.number("floor_max_tilt");
    o.outlierNeighbours = std::size_t(p.integer("outlier_neighbours"));
    o.outlierSigma = p.number("outlier_sigma");
    o.outlierRadius = p.number("outlier_radius");
    o.radiusNeighbours = std::size_t(p.integer("radius_neighbours"));
    o.layerDistance = p.number("layer_distance");
    o.minComponentFraction = p.number("min_component_fraction");
    o.maxRemovedShare = p.number("max_removed_share");
    o.maxFragmentShare = p.number("max_fragment_share");
    o.orient = p.boolean("orient");
    o.denoiseIterations = int(p.integer("denoise_iterations"));
    o.denoiseFeatureDeg = p.number("denoise_feature_angle");
    o.expectBody = p.boolean("expect_body");
    return o;
}

Table removalTable(const std::vector<clean::CleanStep>& steps) {
    std::vector<std::string> names, notes;
    std::vector<double> vertices, triangles, area;
    for (const clean::CleanStep& s : steps) {
        names.push_back(s.step), notes.push_back(s.note);
        vertices.push_back(double(s.vertices)), triangles.push_back(double(s.triangles)), area.push_back(s.area);
    }
    Table table;
    table.addText("step", names).addNumbers("vertices", "count", vertices).addNumbers("triangles", "count", triangles);
    table.addNumbers("area", "m^2", area).addText("note", notes);
    return table;
}

void declareCleanScan(NodeBuilder& b) {
    b.doc("Removes floor, outliers, fragments and doubled layers from a scan; repairs duplicate vertices, degenerate "
          "and needle triangles, non-manifold edges and vertices; reports every removal.")
        .version(6) // 6: the report's first column is the subject id; history: docs/CHANGES.md
        .compute([](ComputeContext& ctx) {
            const io::Mesh& scan = ctx.input<MeshValue>("mesh")->mesh();
            clean::CleanResult result = asNodeError<clean::CleanError>([&] {
                return clean::cleanScan(scan, cleanOptions(ctx.params()),
                                        [&](double f, const std::string& what) { ctx.progress(f, what); });
            });
            for (const std::string& w : result.warnings) ctx.warn(w);
            if (ctx.params().boolean("floor") && !result.floorFound)
                ctx.warn("no floor plane found under the feet: nothing removed as floor");
            ctx.setOutput("mesh", std::make_shared<MeshValue>(std::move(result.mesh)));
            ctx.setOutput("report", std::make_shared<TableValue>(
                                        withSubject(ctx.params().text("subject"), removalTable(result.steps))));
        });
    b.input("mesh", "Mesh").doc("raw scan (triangle mesh or point cloud), metres, z up");
    b.output("mesh", "Mesh").doc("the cleaned scan; attributes kept");
    b.output("report", "Table").doc("one row per step: step, vertices [count], triangles [count], area [m^2], note");
    b.number("weld_tolerance", 1e-5).range(0, 0.01).unit("m").doc("vertices closer than this are merged");
    b.number("needle_ratio", 0.02)
        .range(0, 0.5)
        .doc("shortest/longest edge below this: a needle (collapsed) or cap (removed)");
    b.boolean("floor", true).doc("detect and remove the floor plane under the feet");
    b.number("floor_search_height", 0.15)
        .range(0.0, 1.0)
        .unit("m")
        .doc("height above the lowest point searched for the floor");
    b.number("floor_tolerance", 0.005).range(0.0, 0.1).unit("m").doc("distance to the plane counted as floor");
    b.number("floor_max_tilt", 15.0).range(0.0, 60.0).unit("deg").doc("floor normal within this angle of +z");
    b.integer("outlier_neighbours", 8).range(1, 64).doc("k of the statistical outlier test");
    b.number("outlier_sigma", 3.0).range(0.5, 100.0).doc("standard deviations above the mean k-NN distance");
    b.number("outlier_radius", 0)
        .range(0.0, 1.0)
        .unit("m")
        .doc("radius of the radius outlier test (0: 3 x the scan's median spacing, at least 1 cm)");
    b.integer("radius_neighbours", 3).range(0, 64).doc("fewer neighbours within outlier_radius: outlier (0: off)");
    b.number("layer_distance", 0.002)
        .range(0.0, 0.05)
        .unit("m")
        .doc("a component this close to a larger one is a doubled layer");
    b.number("max_removed_share", 0.03)
        .range(0.0, 1.0)
        .doc("an outlier or fragment step that would remove more of the area (points) removes nothing and warns");
    b.number("max_fragment_share", 0.005)
        .range(0.0, 1.0)
        .doc("fragments with more of the area are kept (detached hands, feet), with a warning");
    b.number("min_component_fraction", 0.01)
        .range(0.0, 1.0)
        .doc("components smaller than this share of the largest are removed");
    b.boolean("orient", true)
        .doc("re-wind triangles to agree within each piece and turn every piece outward (ray visibility)");
    b.integer("denoise_iterations", 0).range(0, 20).doc("bilateral denoising passes (0: off)");
    b.number("denoise_feature_angle", 30.0)
        .range(0.0, 180.0)
        .unit("deg")
        .doc("neighbours whose normals differ more are not averaged");
    b.boolean("expect_body", true).doc("fail unless the scan is body sized (0.3-2.6 m): catches wrong units");
    declareSubject(b);
}

} // namespace

void registerCleanNodes(graph::Registries& r) { addFamily(r.nodes, "clean", {{"scan", declareCleanScan}}); }

} // namespace soma::nodes
