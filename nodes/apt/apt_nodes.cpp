// apt.single, apt.multiscale (the Area Projection Transform of a mesh or point cloud) and
// vdb.export (any Grid or GridStack to a .vdb file with provenance metadata).
#include "nodes/register.h"
#include "nodes/vdb/context_progress.h"
#include "nodes/values/grid_stack_value.h"
#include "nodes/values/grid_value.h"
#include "nodes/values/mesh_value.h"
#include "geometry/vec3.h"

#include "vdb/area_projection.h"

#include <fmt/format.h>

#include <cmath>

namespace soma::nodes {

namespace {

vdb::ProjectionSide sideParam(const ComputeContext& ctx) {
    const std::string& side = ctx.params().text("side");
    return side == "inward"    ? vdb::ProjectionSide::Inward
           : side == "outward" ? vdb::ProjectionSide::Outward
                               : vdb::ProjectionSide::Both;
}

/// Samples of the input and the scales the parameters ask for (0 means the thesis's s).
struct Prepared {
    vdb::SurfaceSamples samples;
    vdb::AreaProjectionSettings settings;
    double referenceLength = 0.0;
};

Prepared prepare(const ComputeContext& ctx) {
    const io::Mesh& mesh = ctx.input<MeshValue>("mesh")->mesh();
    if (mesh.positions.empty()) throw NodeError("input mesh is empty");
    std::vector<openvdb::Vec3s> points;
    points.reserve(mesh.vertexCount());
    for (const io::Vec3f& p : mesh.positions) points.push_back(geometry::toVec3s(p));
    std::vector<openvdb::Vec3s> normals;
    for (const io::Vec3f& n : mesh.normals) normals.push_back(geometry::toVec3s(n));

    Prepared out;
    const double density = ctx.params().number("density");
    double voxel = ctx.params().number("voxel");
    if (mesh.isPointCloud()) {
        if (normals.size() != points.size()) throw NodeError("a point cloud needs one normal per point for the APT");
        double areaPerPoint = ctx.params().number("area_per_point");
        if (areaPerPoint <= 0.0) {
            if (points.size() < 16) throw NodeError("too few points to estimate the sampling density");
            areaPerPoint = vdb::estimateAreaPerPoint(points);
        }
        out.samples = vdb::samplePointCloud(points, normals, areaPerPoint);
        out.referenceLength = vdb::referenceLength(out.samples.totalArea());
        if (voxel <= 0.0) voxel = out.referenceLength;
    } else {
        std::vector<openvdb::Vec3I> triangles;
        triangles.reserve(mesh.triangleCount());
        for (const io::Triangle& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
        double area = 0.0;
        for (const openvdb::Vec3I& t : triangles) {
            for (int i = 0; i < 3; ++i)
                if (t[i] >= points.size()) throw NodeError("triangle index out of range");
            area += 0.5 * (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]).length();
        }
        if (!(area > 0.0)) throw NodeError("mesh has no area");
        out.referenceLength = vdb::referenceLength(area);
        if (voxel <= 0.0) voxel = out.referenceLength;
        const bool useVertexNormals = ctx.params().boolean("vertex_normals") && normals.size() == points.size();
        out.samples = vdb::sampleTriangleMesh(points, triangles, voxel / std::sqrt(density),
                                              useVertexNormals ? &normals : nullptr);
    }
    out.settings.voxelSize = voxel;
    out.settings.kernelScale = ctx.params().number("kernel_scale");
    out.settings.kernel =
        ctx.params().text("kernel") == "gaussian" ? vdb::ProjectionKernel::Gaussian : vdb::ProjectionKernel::Sphere;
    out.settings.side = sideParam(ctx);
    out.settings.gaussianTolerance = ctx.params().number("gaussian_tolerance");
    const std::string sum = ctx.params().text("kernel_sum");
    out.settings.sumMethod = sum == "direct"    ? vdb::KernelSumMethod::Direct
                             : sum == "fourier" ? vdb::KernelSumMethod::Fourier
                                                : vdb::KernelSumMethod::Automatic;
    return out;
}

void declareCommon(NodeBuilder& b) {
    b.input("mesh", "Mesh").doc("triangle mesh (oriented outward for side=inward), or a point cloud with normals");
    b.number("voxel", 0.0).range(0.0, 10.0).unit("m").doc("voxel edge; 0: the thesis's s = sqrt(A / (80 pi))");
    b.number("kernel_scale", 0.5).range(0.05, 0.95).doc("c: the kernel radius is sigma = c R");
    b.choice("kernel", "sphere", {"sphere", "gaussian"})
        .doc("sphere: eq. (1); gaussian: the generalised kernel, same cylinder value");
    b.number("gaussian_tolerance", 0.0)
        .range(0.0, 0.5)
        .doc("gaussian kernel: MAPT values below this stay inactive (1e-2: as sparse as the sphere kernel)");
    b.choice("kernel_sum", "auto", {"auto", "direct", "fourier"})
        .doc("the kernel sum directly (sphere: stencil scatter; gaussian: three 1D passes) or as an FFT convolution in "
             "single precision (the same values to 1e-6 of the largest, those under it inactive); auto: the cheaper");
    b.choice("side", "inward", {"inward", "outward", "both"})
        .doc("parallel surface(s) to project onto; both for unoriented scans");
    b.number("density", 4.0)
        .range(0.25, 256.0)
        .unit("samples/voxel^2")
        .doc("area samples per voxel face area (triangle meshes)");
    b.boolean("vertex_normals", false).doc("project along interpolated vertex normals instead of face normals");
    b.number("area_per_point", 0.0)
        .range(0.0, 1.0)
        .unit("m^2")
        .doc("point clouds: area each point stands for; 0 estimates it");
}

void declareSingle(NodeBuilder& b) {
    b.doc("Area Projection Transform at one radius (eqs. 1, 3): MAPT = 1 at the centre of a sphere of that radius.")
        .version(4) // 4: the Fourier route of a FloatGrid in single precision; history: docs/CHANGES.md
        .compute([](ComputeContext& ctx) {
            ctx.progress(0.0, "sampling");
            Prepared p = prepare(ctx);
            double radius = ctx.params().number("radius");
            if (radius <= 0.0) radius = p.referenceLength;
            p.settings.normalize = ctx.params().boolean("normalize");
            ContextProgress interrupter(ctx, 0.05, 1.0, "area projection");
            openvdb::FloatGrid::Ptr grid;
            try {
                grid = vdb::areaProjection<openvdb::FloatGrid>(p.samples, radius, p.settings, &interrupter);
            } catch (const vdb::Interrupted&) {
                throw NodeError("cancelled");
            }
            stampProvenance(*grid, ctx);
            ctx.setOutput("grid", std::make_shared<GridValue>(grid));
        });
    declareCommon(b);
    b.output("grid", "Grid").doc("'mapt_r<R>' (or 'apt_r<R>' in m^2 when not normalised), metadata soma_radius");
    b.number("radius", 0.0).range(0.0, 10.0).unit("m").doc("projection distance R; 0: s");
    b.boolean("normalize", true).doc("divide by 4 pi R^2 (MAPT, eq. 3); false: APT in m^2 (eq. 1)");
}

void declareMultiscale(NodeBuilder& b) {
    b.doc("Multiscale APT (eqs. 3-4): MAPT per radius, JMAPT = max over radii, SMAPT = radius of that max.")
        .version(4)
        .compute([](ComputeContext& ctx) {
            ctx.progress(0.0, "sampling");
            Prepared p = prepare(ctx);
            std::vector<double> radii = ctx.params().numbers("radii");
            if (radii.empty())
                radii = vdb::thesisRadii(p.referenceLength, static_cast<int>(ctx.params().integer("count")));
            for (double r : radii)
                if (!(r > 0.0)) throw NodeError(fmt::format("radius {} is not positive", r));
            ContextProgress interrupter(ctx, 0.05, 1.0, "multiscale area projection");
            vdb::MultiscaleAreaProjection<openvdb::FloatGrid> result;
            try {
                result = vdb::multiscaleAreaProjection<openvdb::FloatGrid>(
                    p.samples, radii, p.settings, ctx.params().boolean("keep_scales"), &interrupter);
            } catch (const vdb::Interrupted&) {
                throw NodeError("cancelled");
            }
            std::vector<GridStackValue::Scale> scales;
            for (std::size_t i = 0; i < result.scales.size(); ++i) {
                stampProvenance(*result.scales[i], ctx);
                scales.push_back({result.radii[i], result.scales[i]});
            }
            stampProvenance(*result.jmapt, ctx);
            stampProvenance(*result.smapt, ctx);
            ctx.setOutput("stack", std::make_shared<GridStackValue>(std::move(scales), result.jmapt, result.smapt));
        });
    declareCommon(b);
    b.output("stack", "GridStack").doc("mapt_r<R> per radius (when kept), jmapt, smapt (m)");
    b.numbers("radii", {}).min(0.0).unit("m").doc("radii R, a list or {from, to, step}; empty: s, 2s, ... count * s");
    b.integer("count", 10).range(1, 1000).doc("number of thesis radii when 'radii' is empty");
    b.boolean("keep_scales", true).doc("keep the MAPT grid of every radius (false: only jmapt and smapt)");
}

} // namespace

void registerAptNodes(graph::Registries& r) {
    addFamily(r.nodes, "apt", {{"single", declareSingle}, {"multiscale", declareMultiscale}});
}

} // namespace soma::nodes
