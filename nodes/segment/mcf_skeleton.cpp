#include "nodes/segment/mcf_skeleton.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Mean_curvature_flow_skeletonization.h>
#include <CGAL/boost/graph/helpers.h>

#include <cmath>
#include <set>
#include <stdexcept>

namespace soma::segment {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<SurfaceMesh>;
using Skeleton = Skeletonization::Skeleton;

SurfaceMesh toSurfaceMesh(const io::Mesh& mesh) {
    SurfaceMesh sm;
    std::vector<SurfaceMesh::Vertex_index> vertices;
    vertices.reserve(mesh.positions.size());
    for (const auto& p : mesh.positions) vertices.push_back(sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2])));
    for (const auto& f : mesh.triangles)
        if (sm.add_face(vertices[f[0]], vertices[f[1]], vertices[f[2]]) == SurfaceMesh::null_face())
            throw std::invalid_argument("mesh is not an oriented 2-manifold (a face could not be added)");
    if (!CGAL::is_closed(sm)) throw std::invalid_argument("the curve skeleton needs a closed (watertight) mesh");
    return sm;
}

} // namespace

nodes::ShapeGraph meanCurvatureSkeleton(const io::Mesh& mesh, const SkeletonOptions& options) {
    SurfaceMesh sm = toSurfaceMesh(mesh);
    Skeletonization mcs(sm);
    mcs.set_quality_speed_tradeoff(options.qualitySpeedTradeoff);
    mcs.set_is_medially_centered(options.mediallyCentered);
    mcs.set_medially_centered_speed_tradeoff(options.mediallyCenteredTradeoff);
    Skeleton skeleton;
    mcs(skeleton);

    nodes::ShapeGraph g;
    const std::size_t n = boost::num_vertices(skeleton);
    std::vector<float> radius(n, 0.0f);
    for (std::size_t v = 0; v < n; ++v) {
        const auto& p = skeleton[v].point;
        g.nodes.push_back({float(p.x()), float(p.y()), float(p.z())});
        double sum = 0;
        for (auto sv : skeleton[v].vertices) sum += std::sqrt(CGAL::squared_distance(p, sm.point(sv)));
        radius[v] = skeleton[v].vertices.empty() ? 0.0f : float(sum / skeleton[v].vertices.size());
    }
    g.nodeScalars["radius"] = radius;
    // Chain the skeleton's edges into branches between junctions and leaves.
    std::vector<std::vector<std::uint32_t>> around(n);
    for (auto [e, end] = boost::edges(skeleton); e != end; ++e) {
        auto a = std::uint32_t(boost::source(*e, skeleton)), b = std::uint32_t(boost::target(*e, skeleton));
        around[a].push_back(b), around[b].push_back(a);
    }
    std::set<std::pair<std::uint32_t, std::uint32_t>> used;
    auto take = [&](std::uint32_t a, std::uint32_t b) { return used.insert(std::minmax(a, b)).second; };
    auto branchFrom = [&](std::uint32_t start, std::uint32_t next) {
        std::vector<std::uint32_t> line{start};
        std::uint32_t previous = start, current = next;
        for (;;) {
            line.push_back(current);
            if (around[current].size() != 2 || current == start) break;
            std::uint32_t following = around[current][0] == previous ? around[current][1] : around[current][0];
            if (!take(current, following)) break;
            previous = current, current = following;
        }
        g.polylines.push_back(std::move(line)); // header-only use of ShapeGraph: this library links before soma_nodes
    };
    for (std::uint32_t v = 0; v < n; ++v)
        if (around[v].size() != 2)
            for (std::uint32_t w : around[v])
                if (take(v, w)) branchFrom(v, w);
    for (std::uint32_t v = 0; v < n; ++v) // pure cycles
        for (std::uint32_t w : around[v])
            if (take(v, w)) branchFrom(v, w);
    return g;
}

} // namespace soma::segment
