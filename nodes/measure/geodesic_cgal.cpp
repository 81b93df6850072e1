// The CGAL geodesic solvers (heat method, exact shortest paths): the only CGAL translation unit
// of soma_anthro, since CGAL's headers take tens of seconds to compile.
#include "nodes/measure/geodesic_cgal.h"

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <algorithm>
#include <stdexcept>

namespace soma::measure::detail {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = SurfaceMesh::Vertex_index;

/// Vertices keep their soup indices (Surface_mesh numbers them in insertion order).
SurfaceMesh toSurfaceMesh(const TriangleSoup& soup) {
    SurfaceMesh sm;
    for (const Point& p : soup.positions) sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));
    for (std::size_t f = 0; f < soup.triangles.size(); ++f) {
        const io::Triangle& t = soup.triangles[f];
        if (sm.add_face(VertexIndex(t[0]), VertexIndex(t[1]), VertexIndex(t[2])) == SurfaceMesh::null_face())
            throw std::runtime_error(
                "triangle " + std::to_string(f) +
                " makes the mesh non-manifold (CGAL needs a manifold, consistently oriented mesh)");
    }
    return sm;
}

} // namespace

std::vector<std::vector<double>> heatDistances(const TriangleSoup& soup, const std::vector<std::uint32_t>& sources) {
    SurfaceMesh sm = toSurfaceMesh(soup);
    // Intrinsic Delaunay: the landmark splits leave thin triangles, whose cotangent weights the
    // direct Laplacian would get wrong.
    CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<SurfaceMesh, CGAL::Heat_method_3::Intrinsic_Delaunay> heat(
        sm);
    auto field = sm.add_property_map<VertexIndex, double>("v:heat_distance", 0).first;
    std::vector<std::vector<double>> out;
    for (std::uint32_t s : sources) {
        heat.clear_sources();
        heat.add_source(VertexIndex(s));
        heat.estimate_geodesic_distances(field);
        std::vector<double> d(soup.positions.size());
        for (VertexIndex v : sm.vertices()) d[v.idx()] = field[v];
        out.push_back(std::move(d));
    }
    return out;
}

std::vector<ExactLeg> exactShortestPaths(const TriangleSoup& soup, const std::vector<std::uint32_t>& via) {
    using Traits = CGAL::Surface_mesh_shortest_path_traits<Kernel, SurfaceMesh>;
    using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;
    SurfaceMesh sm = toSurfaceMesh(soup);
    // Collects the path's points with `measured` interpolated the same way as the points.
    struct Visitor {
        const SurfaceMesh& sm;
        const TriangleSoup& soup;
        ExactLeg& leg;
        void add(const Point& p, double m) { leg.points.push_back(p), leg.measured.push_back(m); }
        void operator()(SurfaceMesh::Halfedge_index h, double t) {
            // CGAL: t weighs the halfedge's target.
            std::uint32_t a = sm.source(h).idx(), b = sm.target(h).idx();
            const Point &pa = soup.positions[a], &pb = soup.positions[b];
            add({(1 - t) * pa[0] + t * pb[0], (1 - t) * pa[1] + t * pb[1], (1 - t) * pa[2] + t * pb[2]},
                (1 - t) * soup.measured[a] + t * soup.measured[b]);
        }
        void operator()(VertexIndex v) { add(soup.positions[v.idx()], soup.measured[v.idx()]); }
        void operator()(SurfaceMesh::Face_index f, const Traits::Barycentric_coordinates& w) {
            // CGAL's order (triangle_from_face): source(h), target(h), target(next(h)), h = halfedge(f).
            SurfaceMesh::Halfedge_index h = sm.halfedge(f);
            const std::array<std::uint32_t, 3> corner{sm.source(h).idx(), sm.target(h).idx(),
                                                      sm.target(sm.next(h)).idx()};
            Point p{0, 0, 0};
            double m = 0;
            for (int i = 0; i < 3; ++i) {
                for (int c = 0; c < 3; ++c) p[c] += w[i] * soup.positions[corner[i]][c];
                m += w[i] * soup.measured[corner[i]];
            }
            add(p, m);
        }
    };
    std::vector<ExactLeg> legs;
    for (std::size_t i = 0; i + 1 < via.size(); ++i) {
        ShortestPath paths(sm);
        paths.add_source_point(VertexIndex(via[i]));
        ExactLeg leg;
        auto [distance, source] = paths.shortest_distance_to_source_points(VertexIndex(via[i + 1]));
        if (distance >= 0) {
            leg.length = distance;
            Visitor visitor{sm, soup, leg};
            paths.shortest_path_sequence_to_source_points(VertexIndex(via[i + 1]), visitor);
            // CGAL walks from the target back to the source.
            std::reverse(leg.points.begin(), leg.points.end());
            std::reverse(leg.measured.begin(), leg.measured.end());
        }
        legs.push_back(std::move(leg));
    }
    return legs;
}

} // namespace soma::measure::detail
