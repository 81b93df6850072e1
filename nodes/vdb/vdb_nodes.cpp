// vdb.mesh_to_sdf, vdb.sdf_to_mesh and vdb.filter: the mesh <-> level-set round trip.
#include "nodes/register.h"
#include "nodes/values/grid_stack_value.h"
#include "nodes/values/grid_value.h"
#include "nodes/values/mesh_value.h"

#include "vdb/filter.h"
#include "vdb/grid_io.h"
#include "vdb/mesh_volume.h"

#include <fmt/format.h>

#include <filesystem>
#include <map>

namespace soma::nodes {

namespace {

void declareMeshToSdf(NodeBuilder& b) {
    b.doc("Narrow-band signed distance (m, negative inside) of a closed mesh: OpenVDB meshToVolume.")
        .version(1)
        .compute(
            [](ComputeContext& ctx) {
        const io::Mesh& mesh = ctx.input<MeshValue>("mesh")->mesh();
        if (mesh.isPointCloud()) throw NodeError("input mesh has no triangles (a point cloud needs remeshing first)");
        vdb::TriangleSoup soup = vdb::toSoup(mesh);
        if (std::size_t open = vdb::countBoundaryEdges(soup.triangles))
            ctx.warn(fmt::format("mesh is not closed ({} boundary edges): the sign inside holes is unreliable", open));
        openvdb::FloatGrid::Ptr grid =
            vdb::meshToSignedDistance(soup, ctx.params().number("voxel"), ctx.params().number("half_width"));
        grid->setName("sdf");
        stampProvenance(*grid, ctx);
        ctx.setOutput("sdf", std::make_shared<GridValue>(grid));
        });
    b.input("mesh", "Mesh").doc("closed triangle mesh, metres");
    b.output("sdf", "Grid").doc("level set 'sdf', metres, background = half width");
    b.number("voxel", 0.005).range(1e-4, 1.0).unit("m").doc("voxel edge length");
    b.number("half_width", 3.0)
        .range(1.0, 64.0)
        .unit("voxels")
        .doc("narrow band half width on each side of the surface");
}

void declareSdfToMesh(NodeBuilder& b) {
    b.doc("Isosurface of a scalar grid as a triangle mesh: OpenVDB volumeToMesh, quads split.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            openvdb::FloatGrid::ConstPtr grid = ctx.input<GridValue>("sdf")->floatGrid();
            vdb::TriangleSoup soup =
                vdb::signedDistanceToMesh(*grid, ctx.params().number("isovalue"), ctx.params().number("adaptivity"));
            if (soup.triangles.empty())
                throw NodeError(
                    fmt::format("grid '{}' has no isosurface at {}", grid->getName(), ctx.params().number("isovalue")));
            ctx.setOutput("mesh", std::make_shared<MeshValue>(vdb::fromSoup(soup)));
        });
    b.input("sdf", "Grid").doc("float grid, usually a signed distance level set");
    b.output("mesh", "Mesh").doc("the isosurface, triangles wound outward");
    b.number("isovalue", 0.0).range(-1.0, 1.0).unit("m").doc("value of the surface to extract");
    b.number("adaptivity", 0.0).range(0.0, 1.0).doc("0 keeps every voxel face; higher merges flat regions");
}

void declareFilter(NodeBuilder& b) {
    b.doc("Smooths a float grid; level sets stay level sets (LevelSetFilter), others are dilated first.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            openvdb::FloatGrid::ConstPtr grid = ctx.input<GridValue>("grid")->floatGrid();
            const std::string& op = ctx.params().text("op");
            vdb::FilterKind kind = op == "gaussian" ? vdb::FilterKind::Gaussian
                                   : op == "mean"   ? vdb::FilterKind::Mean
                                                    : vdb::FilterKind::Median;
            openvdb::FloatGrid::Ptr result =
                vdb::filterGrid(*grid, kind, static_cast<int>(ctx.params().integer("width")),
                                static_cast<int>(ctx.params().integer("iterations")));
            stampProvenance(*result, ctx);
            ctx.setOutput("grid", std::make_shared<GridValue>(result));
        });
    b.input("grid", "Grid").doc("float grid");
    b.output("grid", "Grid").doc("the filtered grid, same name and class");
    b.choice("op", "gaussian", {"gaussian", "mean", "median"}).doc("kernel");
    b.integer("width", 1).range(1, 16).unit("voxels").doc("kernel half width");
    b.integer("iterations", 1).range(1, 100).doc("number of passes");
}

void declareExport(NodeBuilder& b) {
    b.doc("Writes a Grid or a GridStack to a .vdb file with provenance metadata (Blender, vdb_print).")
        .version(1)
        .compute([](ComputeContext& ctx) {
            const bool hasGrid = ctx.hasInput("grid"), hasStack = ctx.hasInput("stack");
            if (hasGrid == hasStack) throw NodeError("connect exactly one of 'grid' and 'stack'");
            std::filesystem::path path = ctx.path("path");
            if (path.extension() != ".vdb") throw NodeError("path '" + path.string() + "' must end in .vdb");
            std::error_code ec;
            if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
            std::map<std::string, std::string> meta = {
                {"soma_node", ctx.nodeId()},
                {"soma_node_type", ctx.type().name + " v" + std::to_string(ctx.type().version)},
                {"soma_params", ctx.paramsText()},
                {"soma_units", "m"}};
            // Write next to the target and rename, so a reader never sees half a file.
            std::filesystem::path partial = path;
            partial += ".partial";
            try {
                if (hasGrid) {
                    vdb::writeGrids(partial, {ctx.input<GridValue>("grid")->grid()}, meta);
                } else {
                    writeGridStack(partial, *ctx.input<GridStackValue>("stack"), meta);
                }
                std::filesystem::rename(partial, path);
            } catch (const std::exception& e) {
                std::filesystem::remove(partial, ec);
                throw NodeError("cannot write '" + path.string() + "': " + e.what());
            }
        });
    b.input("grid", "Grid").optional().doc("a grid to write (or connect 'stack')");
    b.input("stack", "GridStack").optional().doc("a grid stack to write: every scale grid, jmapt, smapt");
    b.text("path", "").doc("the .vdb file to write, relative to the pipeline file");
}

} // namespace

void registerVdbNodes(graph::Registries& r) {
    addFamily(r.nodes, "vdb",
              {{"mesh_to_sdf", declareMeshToSdf},
               {"sdf_to_mesh", declareSdfToMesh},
               {"filter", declareFilter},
               {"export", declareExport}});
}

} // namespace soma::nodes
