// remesh.poisson and remesh.vdb: one interface ("remesh"), the same ports, swappable by type.
#include "nodes/register.h"
#include "nodes/remesh/remesh_common.h"
#include "nodes/values/mesh_value.h"
#include "nodes/values/table_value.h"

#include <fmt/format.h>

namespace soma::nodes {

namespace {

remesh::FinishOptions finishOptions(const graph::Params& p) {
    remesh::FinishOptions o;
    o.fidelity.supportDistance = p.number("support_distance");
    o.fidelity.fillReach = p.number("fill_reach");
    o.fidelity.maxFillDistance = p.number("max_fill_distance");
    o.isotropicEdge = p.number("isotropic_edge");
    o.isotropicIterations = int(p.integer("isotropic_iterations"));
    o.checkSelfIntersections = p.boolean("check_self_intersections");
    return o;
}

void declarePorts(NodeBuilder& b) {
    b.interface("remesh");
    b.input("mesh", "Mesh").doc("cleaned scan (triangles or points), metres, z up");
    b.output("mesh", "Mesh")
        .doc("closed, manifold, self-intersection-free triangle mesh wound outward, with per-vertex scalar "
             "'measured': 1 on measured skin, 0 on surface invented to fill holes");
    b.output("quality", "Table")
        .summary({"skin_to_surface_p95", "surface_to_skin_p95", "largest_fill", "largest_hole"})
        .doc("one row: skin-to-surface and surface-to-skin distances (mean, p95, max), fill area and largest "
             "fill patch, farthest fill, largest hole, holes, pieces removed");
}

// The parameters' defaults are the option structs' own, so the library and the node agree.
void declareFinishParams(NodeBuilder& b) {
    const remesh::FinishOptions d;
    b.number("support_distance", d.fidelity.supportDistance)
        .range(1e-5, 0.1)
        .unit("m")
        .doc("output vertices this close to the scan count as measured");
    b.number("fill_reach", d.fidelity.fillReach)
        .range(0.5, 10.0)
        .doc("a fill may lie this many times its nearest hole's radius from the scan (farther fails: a balloon)");
    b.number("max_fill_distance", d.fidelity.maxFillDistance)
        .range(0.005, 1.0)
        .unit("m")
        .doc("no fill farther than this from the scan (farther fails)");
    b.number("isotropic_edge", d.isotropicEdge)
        .range(0.0, 0.1)
        .unit("m")
        .doc("target edge of isotropic remeshing (0: off)");
    b.integer("isotropic_iterations", d.isotropicIterations).range(1, 20).doc("isotropic remeshing passes");
    b.boolean("check_self_intersections", d.checkSelfIntersections)
        .doc("verify the result has no self-intersection (fails the node if it has)");
    declareSubject(b);
}

Table qualityTable(const remesh::RemeshQuality& q) {
    Table t;
    const auto stats = [&t](const char* name, const remesh::DistanceStats& s) {
        t.addNumbers(std::string(name) + "_mean", "m", {s.areaMean})
            .addNumbers(std::string(name) + "_p95", "m", {s.areaP95});
        t.addNumbers(std::string(name) + "_max", "m", {s.max});
    };
    stats("skin_to_surface", q.skinToSurface);
    stats("surface_to_skin", q.surfaceToSkin);
    t.addNumbers("fill_area", "m^2", {q.fillArea}).addNumbers("largest_fill", "m^2", {q.largestFillArea});
    t.addNumbers("farthest_fill", "m", {q.maxFillDistance}).addNumbers("largest_hole", "m", {q.largestHoleDiameter});
    t.addNumbers("holes", "count", {double(q.holes)}).addNumbers("pieces_removed", "count", {double(q.piecesRemoved)});
    return t;
}

void publish(ComputeContext& ctx, remesh::RemeshResult result) {
    for (const std::string& w : result.warnings) ctx.warn(w);
    ctx.setOutput("quality", std::make_shared<TableValue>(
                                 withSubject(ctx.params().text("subject"), qualityTable(result.quality))));
    ctx.setOutput("mesh", std::make_shared<MeshValue>(std::move(result.mesh)));
}

void declarePoisson(NodeBuilder& b) {
    b.doc("Watertight surface by Poisson reconstruction (CGAL), contoured on a sparse OpenVDB band; unsupported pieces "
          "trimmed.")
        .version(11) // 11: the quality table's first column is the subject id; history: docs/CHANGES.md
        .compute([](ComputeContext& ctx) {
            const graph::Params& p = ctx.params();
            remesh::PoissonRemeshOptions o;
            const std::string& normals = p.text("normals");
            o.normals = normals == "scan"       ? remesh::NormalSource::Scan
                        : normals == "estimate" ? remesh::NormalSource::Estimate
                                                : remesh::NormalSource::Auto;
            o.normalNeighbours = int(p.integer("normal_neighbours"));
            o.minPointDistance = p.number("min_point_distance");
            o.pointSpacing = p.number("point_spacing");
            o.solver.radiusEdgeRatio = p.number("radius_edge_ratio");
            o.solver.maxSolverIterations = int(p.integer("max_solver_iterations"));
            o.contour.voxel = p.number("voxel");
            o.contour.adaptivity = p.number("adaptivity");
            o.contour.maxSamples = std::size_t(p.integer("max_samples"));
            o.contour.zeroSteps = int(p.integer("zero_steps"));
            o.finish = finishOptions(p);
            const io::Mesh& scan = ctx.input<MeshValue>("mesh")->mesh();
            asNodeError<remesh::RemeshError>([&] {
                publish(ctx,
                        remesh::remeshPoisson(scan, o, [&](double f, const std::string& w) { ctx.progress(f, w); }));
            });
        });
    declarePorts(b);
    const remesh::PoissonRemeshOptions d;
    b.choice("normals", "auto", {"auto", "scan", "estimate"})
        .doc("auto: the scan's normals or triangle winding, else estimated (jet + MST)");
    b.integer("normal_neighbours", d.normalNeighbours)
        .range(6, 100)
        .doc("neighbours for normal estimation and orientation");
    b.number("min_point_distance", d.minPointDistance)
        .range(0.0, 0.05)
        .unit("m")
        .doc("drop points closer than this to a kept one before the solve (0: all points; 1.5 mm halves the time, "
             "docs/remesh.md)");
    b.number("point_spacing", d.pointSpacing)
        .range(0.0, 0.05)
        .unit("m")
        .doc("thin the scan to one point per cell this size before the solve (0: all points)");
    b.number("radius_edge_ratio", d.solver.radiusEdgeRatio)
        .range(2.0, 10.0)
        .doc("Delaunay refinement's bound on circumradius / shortest edge of a tetrahedron (CGAL's 2.5; 3 is about 18% "
             "faster, docs/remesh.md)");
    b.integer("max_solver_iterations", d.solver.maxSolverIterations)
        .range(10, 100000)
        .doc("bound on conjugate-gradient iterations");
    b.number("voxel", d.contour.voxel).range(1e-4, 0.1).unit("m").doc("contouring step of the implicit function");
    b.number("adaptivity", d.contour.adaptivity).range(0.0, 1.0).doc("volumeToMesh adaptivity (0: uniform triangles)");
    b.integer("max_samples", static_cast<std::int64_t>(d.contour.maxSamples))
        .range(1000, 1'000'000'000)
        .doc("bound on function evaluations (memory, time)");
    b.integer("zero_steps", d.contour.zeroSteps)
        .range(0, 10)
        .doc("Newton steps moving the contour's vertices onto the function's zero (0: volumeToMesh's interpolated "
             "positions); steps that make the surface cross itself are undone");
    declareFinishParams(b);
}

void declareVdb(NodeBuilder& b) {
    b.doc("Watertight surface on OpenVDB that closes holes, not gaps: a morphological closing at hole_size kept only "
          "as plugs near the scan's open rims and under the skin continued across each hole, then the scan and its "
          "plugs closed at seam_size.")
        .version(8) // 8: a seal that leaves the skin behind counts as leaked; history: docs/CHANGES.md
        .compute([](ComputeContext& ctx) {
            const graph::Params& p = ctx.params();
            remesh::VdbRemeshOptions o;
            o.closing.voxel = p.number("voxel");
            o.closing.holeSize = p.number("hole_size");
            o.closing.seamSize = p.number("seam_size");
            o.closing.adaptivity = p.number("adaptivity");
            o.closing.closeBottom = p.boolean("close_bottom");
            o.closing.maxVoxels = std::size_t(p.integer("max_voxels"));
            o.finish = finishOptions(p);
            const io::Mesh& scan = ctx.input<MeshValue>("mesh")->mesh();
            asNodeError<remesh::RemeshError>([&] {
                publish(ctx, remesh::remeshVdb(scan, o, [&](double f, const std::string& w) { ctx.progress(f, w); }));
            });
        });
    declarePorts(b);
    const remesh::ClosingOptions d;
    b.number("voxel", d.voxel).range(1e-4, 0.1).unit("m").doc("voxel edge");
    b.number("hole_size", d.holeSize)
        .range(0.001, 1.0)
        .unit("m")
        .doc("holes up to this width close (9 cm: the virtual scanner's armpits, docs/geometry_libraries.md)");
    b.number("seam_size", d.seamSize)
        .range(0.0, 0.2)
        .unit("m")
        .doc("cracks and gaps up to this width are bridged everywhere, wider (x1.5 per try) where a seal leaks; holes "
             "are told by their rims (0: hole_size bridges gaps too)");
    b.number("adaptivity", d.adaptivity).range(0.0, 1.0).doc("volumeToMesh adaptivity (0: uniform triangles)");
    b.boolean("close_bottom", d.closeBottom)
        .doc("seal the lowest openings (soles left by floor removal) with a flat slab");
    b.integer("max_voxels", static_cast<std::int64_t>(d.maxVoxels))
        .range(1000, 1'000'000'000)
        .doc("bound on active voxels (memory, time)");
    declareFinishParams(b);
}

} // namespace

void registerRemeshNodes(graph::Registries& r) {
    addFamily(r.nodes, "remesh", {{"poisson", declarePoisson}, {"vdb", declareVdb}});
}

} // namespace soma::nodes
