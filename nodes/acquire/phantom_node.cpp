// acquire.phantom: analytic test subjects with exactly known geometry.
#include "nodes/register.h"
#include "nodes/values/mesh_value.h"

#include "hw/phantoms.h"

namespace soma::nodes {

namespace {

void declarePhantom(graph::NodeBuilder& b) {
    b.doc("An analytic phantom (sphere, ellipsoid, cylinder, capsule, torus) as a closed mesh, centred at the origin.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            const graph::Params& p = ctx.params();
            const std::string& shape = p.text("shape");
            double r = p.number("radius");
            auto detail = static_cast<int>(p.integer("detail"));
            int segments = 8 << detail; // around the axis; detail 5 gives 256
            io::Mesh mesh = shape == "sphere" ? hw::sphere(r, detail)
                            : shape == "ellipsoid"
                                ? hw::ellipsoid(p.numbers("semi_axes").at(0), p.numbers("semi_axes").at(1),
                                                p.numbers("semi_axes").at(2), detail)
                            : shape == "cylinder" ? hw::cylinder(r, p.number("height"), segments)
                            : shape == "capsule"  ? hw::capsule(r, p.number("height"), segments)
                                                  : hw::torus(r, p.number("minor_radius"), segments);
            ctx.setOutput("mesh", std::make_shared<MeshValue>(std::move(mesh)));
        });
    b.output("mesh", "Mesh").doc("closed, outward-wound triangle mesh, metres");
    b.choice("shape", "sphere", {"sphere", "ellipsoid", "cylinder", "capsule", "torus"}).doc("which phantom");
    b.number("radius", 0.1).range(1e-3, 10.0).unit("m").doc("radius (torus: radius of the centre circle)");
    b.number("height", 0.3)
        .range(0.0, 10.0)
        .unit("m")
        .doc("cylinder height, or capsule length between its hemispheres");
    b.number("minor_radius", 0.03).range(1e-3, 10.0).unit("m").doc("torus tube radius");
    b.numbers("semi_axes", {0.15, 0.1, 0.3}).range(1e-3, 10.0).unit("m").doc("ellipsoid semi-axes along x, y, z");
    b.integer("detail", 5).range(0, 7).doc("tessellation level: sphere subdivisions, 8 * 2^detail segments around");
}

} // namespace

void registerAcquireNodes(graph::Registries& r) { addFamily(r.nodes, "acquire", {{"phantom", declarePhantom}}); }

} // namespace soma::nodes
