// The only translation unit of the remesh family that includes CGAL (29 s and 1.5 GB to compile).
#include "nodes/remesh/cgal_tools.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Poisson_reconstruction_function.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/grid_simplify_point_set.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <limits>
#include <map>
#include <numeric>

namespace soma::remesh {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using PointNormal = std::pair<Point, Vector>;
using PointMap = CGAL::First_of_pair_property_map<PointNormal>;
using NormalMap = CGAL::Second_of_pair_property_map<PointNormal>;
using Function = CGAL::Poisson_reconstruction_function<Kernel>;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

using SparseRows = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
using Range = tbb::blocked_range<Eigen::Index>;
constexpr Eigen::Index kSolverGrain = 8192;

/// Sum of `term(i)` over [0, n) on all threads, in a fixed split and join order, so the solve
/// gives the same bits whatever the thread count and schedule.
template <typename Term>
double deterministicSum(Eigen::Index n, const Term& term) {
    return tbb::parallel_deterministic_reduce(
        Range(0, n, kSolverGrain), 0.0,
        [&](const Range& r, double sum) {
        for (Eigen::Index i = r.begin(); i != r.end(); ++i) sum += term(i);
        return sum;
        },
        std::plus<double>());
}

/// Jacobi-preconditioned conjugate gradients: the steps and stopping rule of Eigen's
/// ConjugateGradient with its DiagonalPreconditioner, with the matrix-vector product and the
/// dot products on all threads (Eigen's own product of a half-stored matrix is serial). Returns
/// the iterations used; x starts at 0.
int conjugateGradient(const SparseRows& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, int maxIterations,
                      double tolerance) {
    const Eigen::Index n = b.size();
    Eigen::VectorXd inverseDiagonal(n), residual = b, z(n), p(n), ap(n);
    for (Eigen::Index i = 0; i < n; ++i) inverseDiagonal[i] = a.coeff(i, i) != 0 ? 1 / a.coeff(i, i) : 1;
    x.setZero(n);
    const double rhsNorm2 = deterministicSum(n, [&](Eigen::Index i) { return b[i] * b[i]; });
    if (rhsNorm2 == 0) return 0;
    const double threshold = std::max(tolerance * tolerance * rhsNorm2, std::numeric_limits<double>::min());
    if (rhsNorm2 < threshold) return 0; // residual = b at x = 0
    p = inverseDiagonal.cwiseProduct(residual);
    double rz = deterministicSum(n, [&](Eigen::Index i) { return residual[i] * p[i]; });
    int iteration = 0;
    while (iteration < maxIterations) {
        double pAp = deterministicSum(n, [&](Eigen::Index i) {
            double sum = 0;
            for (SparseRows::InnerIterator it(a, i); it; ++it) sum += it.value() * p[it.index()];
            ap[i] = sum;
            return p[i] * sum;
        });
        const double alpha = rz / pAp;
        double residualNorm2 = deterministicSum(n, [&](Eigen::Index i) {
            x[i] += alpha * p[i];
            residual[i] -= alpha * ap[i];
            return residual[i] * residual[i];
        });
        if (residualNorm2 < threshold) break;
        const double rzOld = rz;
        rz = deterministicSum(n, [&](Eigen::Index i) {
            z[i] = inverseDiagonal[i] * residual[i];
            return residual[i] * z[i];
        });
        const double beta = rz / rzOld;
        tbb::parallel_for(Range(0, n, kSolverGrain), [&](const Range& r) {
            for (Eigen::Index i = r.begin(); i != r.end(); ++i) p[i] = z[i] + beta * p[i];
        });
        ++iteration;
    }
    return iteration;
}

Point toPoint(const io::Vec3f& p) { return Point(p[0], p[1], p[2]); }

void orientOutward(OrientedPoints& out) {
    double cx = 0, cy = 0, cz = 0;
    for (const io::Vec3f& p : out.points) cx += p[0], cy += p[1], cz += p[2];
    double n = double(out.points.size());
    cx /= n, cy /= n, cz /= n;
    double outward = 0;
    for (std::size_t i = 0; i < out.points.size(); ++i)
        outward += (out.points[i][0] - cx) * out.normals[i][0] + (out.points[i][1] - cy) * out.normals[i][1] +
                   (out.points[i][2] - cz) * out.normals[i][2];
    if (outward < 0)
        for (io::Vec3f& normal : out.normals) normal = {-normal[0], -normal[1], -normal[2]};
}

SurfaceMesh toSurfaceMesh(const io::Mesh& mesh) {
    std::vector<Point> points;
    points.reserve(mesh.vertexCount());
    for (const io::Vec3f& p : mesh.positions) points.push_back(toPoint(p));
    std::vector<std::array<std::size_t, 3>> faces;
    faces.reserve(mesh.triangleCount());
    for (const io::Triangle& t : mesh.triangles) faces.push_back({t[0], t[1], t[2]});
    SurfaceMesh out;
    if (!PMP::is_polygon_soup_a_polygon_mesh(faces))
        throw RemeshError("mesh is not an oriented 2-manifold: cannot build a halfedge mesh");
    PMP::polygon_soup_to_polygon_mesh(points, faces, out);
    return out;
}

io::Mesh fromSurfaceMesh(const SurfaceMesh& mesh) {
    io::Mesh out;
    std::vector<std::uint32_t> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), 0);
    for (SurfaceMesh::Vertex_index v : mesh.vertices()) {
        index[v] = static_cast<std::uint32_t>(out.positions.size());
        const Point& p = mesh.point(v);
        out.positions.push_back({float(p.x()), float(p.y()), float(p.z())});
    }
    for (SurfaceMesh::Face_index f : mesh.faces()) {
        io::Triangle t{};
        int i = 0;
        for (SurfaceMesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) t[i++ % 3] = index[v];
        out.triangles.push_back(t);
    }
    return out;
}

} // namespace

OrientedPoints estimateNormals(const std::vector<io::Vec3f>& points, int neighbours, std::size_t* dropped) {
    if (points.size() < std::size_t(neighbours) + 1) throw RemeshError("too few points to estimate normals");
    std::vector<PointNormal> cloud;
    cloud.reserve(points.size());
    for (const io::Vec3f& p : points) cloud.emplace_back(toPoint(p), Vector(0, 0, 0));
    auto params = CGAL::parameters::point_map(PointMap()).normal_map(NormalMap());
    CGAL::jet_estimate_normals<CGAL::Parallel_if_available_tag>(cloud, neighbours, params);
    auto unoriented = CGAL::mst_orient_normals(cloud, neighbours, params);
    if (dropped) *dropped = static_cast<std::size_t>(std::distance(unoriented, cloud.end()));
    cloud.erase(unoriented, cloud.end());
    OrientedPoints out;
    for (const PointNormal& pn : cloud) {
        out.points.push_back({float(pn.first.x()), float(pn.first.y()), float(pn.first.z())});
        out.normals.push_back({float(pn.second.x()), float(pn.second.y()), float(pn.second.z())});
    }
    if (out.points.empty()) throw RemeshError("no point could be given an oriented normal");
    orientOutward(out);
    return out;
}

double MongePatch::heightAbove(const io::Vec3f& p) const {
    double u = 0, v = 0, w = 0;
    for (int k = 0; k < 3; ++k) {
        const double d = double(p[k]) - origin[k];
        u += d * d1[k], v += d * d2[k], w += d * normal[k];
    }
    return w - 0.5 * (k1 * u * u + k2 * v * v);
}

std::optional<MongePatch> fitMongePatch(const std::vector<io::Vec3f>& points, const io::Vec3f& outward) {
    using Fitting = CGAL::Monge_via_jet_fitting<Kernel>;
    if (points.size() < 6) return std::nullopt; // a degree-2 jet has 6 coefficients
    std::vector<Point> in;
    in.reserve(points.size());
    for (const io::Vec3f& p : points) in.push_back(toPoint(p));
    Fitting fitting;
    Fitting::Monge_form form = fitting(in.begin(), in.end(), 2, 2);
    // The PCA's smallest spread must be the normal: points along a curve give no plane.
    if (!(fitting.pca_basis(1).first > 4 * fitting.pca_basis(2).first)) return std::nullopt;
    form.comply_wrt_given_normal(Vector(outward[0], outward[1], outward[2]));
    auto toVec = [](const Vector& v) { return io::Vec3f{float(v.x()), float(v.y()), float(v.z())}; };
    MongePatch patch;
    const Point o = form.origin();
    patch.origin = {float(o.x()), float(o.y()), float(o.z())};
    patch.d1 = toVec(form.maximal_principal_direction());
    patch.d2 = toVec(form.minimal_principal_direction());
    patch.normal = toVec(form.normal_direction());
    patch.k1 = form.principal_curvatures(0), patch.k2 = form.principal_curvatures(1);
    if (!std::isfinite(patch.k1) || !std::isfinite(patch.k2)) return std::nullopt;
    return patch;
}

OrientedPoints thinOnGrid(const OrientedPoints& input, double spacing) {
    if (!(spacing > 0) || input.points.empty()) return input;
    std::vector<std::pair<Point, std::size_t>> indexed;
    indexed.reserve(input.points.size());
    for (std::size_t i = 0; i < input.points.size(); ++i) indexed.emplace_back(toPoint(input.points[i]), i);
    auto removed = CGAL::grid_simplify_point_set(
        indexed, spacing,
        CGAL::parameters::point_map(CGAL::First_of_pair_property_map<std::pair<Point, std::size_t>>()));
    indexed.erase(removed, indexed.end());
    std::sort(indexed.begin(), indexed.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    OrientedPoints out;
    out.points.reserve(indexed.size()), out.normals.reserve(indexed.size());
    for (const auto& [point, i] : indexed)
        out.points.push_back(input.points[i]), out.normals.push_back(input.normals[i]);
    return out;
}

namespace {

using Triangulation = Function::Triangulation;
using Cell = Triangulation::Cell_handle;
using Vertex = Triangulation::Vertex_handle;
using Edge = Triangulation::Edge;

using Delaunay = Triangulation; // inside CGAL's classes `Triangulation` names a CGAL template
using SizingField = CGAL::internal::Poisson::Constant_sizing_field<Delaunay>;
using CellCriteria = CGAL::Poisson_mesh_cell_criteria_3<Delaunay, SizingField, SizingField>;
using RefinementBall = Kernel::Sphere_3;
using BallOracle = CGAL::Surface_mesh_traits_generator_3<RefinementBall>::type;

/// The queue of cells to refine, worst first and, among equal qualities, first come first
/// served. CGAL's Double_map_container keeps it in a Boost.Bimap whose insertion is hinted by the
/// cells' addresses, so cells of equal quality (congruent tetrahedra are common in the first
/// rounds) were taken in an order set by the heap: one default job in five refined to 352,683
/// Delaunay vertices instead of 352,681 and moved the surface by micrometres.
class CellQueue {
public:
    using Quality = CellCriteria::Cell_quality;
    using Element = Cell;

    bool no_longer_element_to_refine_impl() const { return byQuality_.empty(); }
    Cell get_next_element_impl() const { return byQuality_.begin()->second; }
    void add_bad_element(Cell c, const Quality& q) {
        if (!entry_.count(c)) entry_.emplace(c, byQuality_.emplace(q, c)); // emplace: after its equals
    }
    void pop_next_element_impl() {
        entry_.erase(byQuality_.begin()->second);
        byQuality_.erase(byQuality_.begin());
    }
    void remove_element(Cell c) {
        auto it = entry_.find(c);
        if (it == entry_.end()) return;
        byQuality_.erase(it->second);
        entry_.erase(it);
    }
    std::size_t size() const { return byQuality_.size(); }

private:
    std::multimap<Quality, Cell> byQuality_;
    std::map<Cell, std::multimap<Quality, Cell>::iterator> entry_; // lookup only: its order is never used
};

using RefinerBase = CGAL::Poisson_mesher_level_impl_base<Delaunay, CellCriteria, RefinementBall, BallOracle, CellQueue>;
using RefinerLevel = CGAL::Mesher_level<Delaunay, class Refiner, Cell, CGAL::Null_mesher_level,
                                        CGAL::Triangulation_mesher_level_traits_3<Delaunay>>;

/// CGAL's Poisson_mesher_level (what poisson_refine_triangulation runs) over CellQueue.
class Refiner : public RefinerBase, public RefinerLevel {
public:
    Refiner(Delaunay& tr, CellCriteria criteria, RefinementBall& ball, BallOracle& oracle,
            CGAL::Null_mesher_level& none)
        : RefinerBase(tr, criteria, 10'000'000u, ball, oracle), RefinerLevel(none) {}
};

/// Poisson_reconstruction_function::compute_implicit_function of CGAL 5 (Delaunay refinement,
/// the Poisson system over the triangulation's vertices, then f shifted to 0 at the inputs'
/// median), with the system assembled on all threads. CGAL assembles it row by row on one
/// thread inside a private method: 3.8 s of the default job's 13 s remesh. The steps and the
/// arithmetic are CGAL's (non-normalized divergence, cotan weight = Voronoi face area / primal
/// edge length, screening lambda 0.1 on input vertices, one hull vertex fixed at 0, the lower
/// triangle of the matrix kept), so the function is the same up to summation order (test
/// PoissonReference: within 1.3e-7 of its range on an ellipsoid).
class PoissonSystem {
public:
    explicit PoissonSystem(Triangulation& tr) : tr_(tr) {}

    /// CGAL's refinement: tetrahedra up to a radius-edge ratio (CGAL: 2.5), cells under a fifth of
    /// the bounding radius, in a sphere 1.5 times the input's, after each fraction of the points is
    /// inserted (refining once after all of them took 3.4 times as long on the default job).
    void refine(double radiusEdgeRatio) {
        CGAL::Poisson_visitor visitor;
        const double radius = std::sqrt(tr_.bounding_sphere().squared_radius());
        const CellCriteria criteria(radiusEdgeRatio * radiusEdgeRatio, SizingField(CGAL::square(radius / 5)),
                                    SizingField());
        RefinementBall ball(tr_.bounding_sphere().center(), tr_.bounding_sphere().squared_radius() * 1.5 * 1.5);
        BallOracle oracle;
        CGAL::Null_mesher_level none;
        do {
            Refiner refiner(tr_, criteria, ball, oracle, none);
            refiner.scan_triangulation();
            refiner.refine(CGAL::Null_mesh_visitor());
        } while (tr_.insert_fraction(visitor));
    }

    /// Rows of the full symmetric matrix (from the lower triangle, as CGAL's symmetric matrix
    /// stores it) and the right-hand side, over the unconstrained vertices in iteration order.
    void assemble(SparseRows& a, Eigen::VectorXd& b) {
        indexCells();
        Cell hull = tr_.infinite_vertex()->cell();
        Vertex fixed = hull->vertex((hull->index(tr_.infinite_vertex()) + 1) & 3);
        tr_.constrain(fixed);
        fixed->f() = 0;
        const Eigen::Index n = tr_.index_unconstrained_vertices();
        // Rows in Hilbert order of their vertices: neighbouring vertices share cells, and the
        // cells lie in memory in no spatial order, so this order misses the cache less.
        std::vector<std::pair<Point, Vertex>> vertices;
        vertices.reserve(std::size_t(n));
        for (auto v = tr_.finite_vertices_begin(); v != tr_.finite_vertices_end(); ++v)
            if (!tr_.is_constrained(v)) vertices.emplace_back(v->point(), v);
        using ByPoint = CGAL::First_of_pair_property_map<std::pair<Point, Vertex>>;
        CGAL::spatial_sort(vertices.begin(), vertices.end(), CGAL::Spatial_sort_traits_adapter_3<Kernel, ByPoint>());
        std::vector<std::vector<std::pair<int, double>>> lower(vertices.size()); // (column <= row, value)
        b.resize(n);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices.size(), 256),
                          [&](const tbb::blocked_range<std::size_t>& r) {
            Star star;
            for (std::size_t k = r.begin(); k != r.end(); ++k) {
                const Vertex v = vertices[k].second;
                star.gather(v);
                double& rhs = b[Eigen::Index(v->index())];
                rhs = divergence(star);
                lower[v->index()] = row(star, rhs);
            }
        });
        symmetricRows(lower, a);
    }

    /// Writes the solution to the vertices and shifts f to 0 at the median over the input
    /// vertices, negative inside (CGAL's set_contouring_value).
    void store(const Eigen::VectorXd& x) {
        for (auto v = tr_.finite_vertices_begin(); v != tr_.finite_vertices_end(); ++v)
            if (!tr_.is_constrained(v)) v->f() = x[v->index()];
        std::vector<double> input;
        for (auto v = tr_.finite_vertices_begin(); v != tr_.finite_vertices_end(); ++v)
            if (v->type() == Triangulation::INPUT) input.push_back(v->f());
        std::sort(input.begin(), input.end());
        const std::size_t half = input.size() / 2;
        const double median = 0.5 * (input[half] + input[std::min(half + 1, input.size() - 1)]);
        for (auto v = tr_.finite_vertices_begin(); v != tr_.finite_vertices_end(); ++v) v->f() -= median;
        std::vector<Vertex> hull;
        tr_.adjacent_vertices(tr_.infinite_vertex(), std::back_inserter(hull));
        const std::size_t negative =
            std::size_t(std::count_if(hull.begin(), hull.end(), [](Vertex v) { return v->f() < 0; }));
        if (negative > hull.size() / 2)
            for (auto v = tr_.finite_vertices_begin(); v != tr_.finite_vertices_end(); ++v) v->f() = -v->f();
    }

private:
    void indexCells() {
        int i = 0;
        for (auto c = tr_.finite_cells_begin(); c != tr_.finite_cells_end(); ++c) c->info() = i++;
        dual_.resize(std::size_t(i));
        std::vector<Cell> cells;
        cells.reserve(std::size_t(i));
        for (auto c = tr_.finite_cells_begin(); c != tr_.finite_cells_end(); ++c) cells.push_back(c);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells.size(), 4096),
                          [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t k = r.begin(); k != r.end(); ++k) dual_[k] = tr_.dual(cells[k]);
        });
    }

    /// The cells around a vertex and its neighbours, each with one cell it shares with the vertex.
    /// Not the TDS's incident_cells: that walk marks cells, so it cannot run on many threads, and
    /// its thread-safe variant allocates a hash set per call. A vertex has some 25 cells around it,
    /// so a linear search is the cheaper test for a cell already found.
    struct Star {
        Vertex centre;
        std::vector<Cell> cells;
        std::vector<std::pair<Vertex, Cell>> neighbours;

        void gather(Vertex v) {
            centre = v;
            cells.assign(1, v->cell());
            neighbours.clear();
            for (std::size_t head = 0; head < cells.size(); ++head) {
                const Cell c = cells[head];
                for (int i = 0; i < 4; ++i) {
                    const Vertex u = c->vertex(i);
                    if (u == v) continue;
                    if (std::none_of(neighbours.begin(), neighbours.end(), [&](const auto& n) { return n.first == u; }))
                        neighbours.emplace_back(u, c);
                    const Cell next = c->neighbor(i);
                    if (std::find(cells.begin(), cells.end(), next) == cells.end()) cells.push_back(next);
                }
            }
        }
    };

    double divergence(const Star& star) const {
        double div = 0;
        for (Cell cell : star.cells) {
            if (tr_.is_infinite(cell)) continue;
            const int index = cell->index(star.centre);
            const Point& a = cell->vertex(Triangulation::vertex_triple_index(index, 0))->point();
            const Point& b = cell->vertex(Triangulation::vertex_triple_index(index, 1))->point();
            const Point& c = cell->vertex(Triangulation::vertex_triple_index(index, 2))->point();
            div += CGAL::cross_product(b - a, c - a) *
                   (cell->vertex((index + 1) % 4)->normal() + cell->vertex((index + 2) % 4)->normal() +
                    cell->vertex((index + 3) % 4)->normal());
        }
        return div;
    }

    /// Row vi's part of the lower triangle: -c_ij for the neighbours j < i, and the sum of those
    /// c_ij and of those to the fixed vertex (which moves to the right-hand side) in place of the
    /// diagonal; symmetricRows adds the c_ij of the rows below. Each weight is computed once,
    /// where CGAL computes it from both ends and keeps one (its matrix stores the lower triangle).
    std::vector<std::pair<int, double>> row(const Star& star, double& rhs) const {
        const Vertex vi = star.centre;
        std::vector<std::pair<int, double>> out;
        out.reserve(star.neighbours.size() / 2 + 2);
        double diagonal = 0;
        for (const auto& [vj, cell] : star.neighbours) {
            const bool fixed = tr_.is_constrained(vj);
            if (tr_.is_infinite(vj) || !(fixed || vj->index() < vi->index())) continue;
            const double cij = voronoiFaceArea(Edge(cell, cell->index(vi), cell->index(vj))) /
                               std::sqrt(CGAL::squared_distance(vi->point(), vj->point()));
            if (fixed)
                rhs -= cij * vj->f();
            else
                out.emplace_back(int(vj->index()), -cij);
            diagonal += cij;
        }
        out.emplace_back(int(vi->index()), vi->type() == Triangulation::INPUT ? diagonal + kScreening : diagonal);
        return out;
    }

    /// The full symmetric matrix, row-major, from its lower triangle given row by row (each row's
    /// diagonal entry last, still without the weights of the rows below).
    static void symmetricRows(std::vector<std::vector<std::pair<int, double>>>& lower, SparseRows& a) {
        for (std::size_t i = 0; i < lower.size(); ++i)
            for (std::size_t k = 0; k + 1 < lower[i].size(); ++k)
                lower[std::size_t(lower[i][k].first)].back().second -= lower[i][k].second;
        const Eigen::Index n = Eigen::Index(lower.size());
        std::vector<int> start(lower.size() + 1, 0);
        for (std::size_t i = 0; i < lower.size(); ++i)
            for (const auto& [j, value] : lower[i]) ++start[i + 1], start[std::size_t(j) + 1] += j != int(i);
        std::partial_sum(start.begin(), start.end(), start.begin());
        a.resize(n, n);
        a.resizeNonZeros(start.back());
        std::copy(start.begin(), start.end(), a.outerIndexPtr());
        std::vector<int> next(start.begin(), start.end() - 1);
        auto put = [&](int i, int j, double value) {
            a.innerIndexPtr()[next[std::size_t(i)]] = j;
            a.valuePtr()[next[std::size_t(i)]++] = value;
        };
        for (std::size_t i = 0; i < lower.size(); ++i)
            for (const auto& [j, value] : lower[i]) {
                put(int(i), j, value);
                if (j != int(i)) put(j, int(i), value);
            }
        // Columns in order within each row (Eigen's triangular views expect it).
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lower.size(), 4096),
                          [&](const tbb::blocked_range<std::size_t>& r) {
            std::vector<std::pair<int, double>> entries;
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                entries.clear();
                for (int k = start[i]; k < start[i + 1]; ++k)
                    entries.emplace_back(a.innerIndexPtr()[k], a.valuePtr()[k]);
                std::sort(entries.begin(), entries.end());
                for (int k = start[i]; k < start[i + 1]; ++k)
                    a.innerIndexPtr()[k] = entries[std::size_t(k - start[i])].first,
                    a.valuePtr()[k] = entries[std::size_t(k - start[i])].second;
            }
        });
    }

    /// Area of the edge's dual Voronoi face (CGAL's area_voronoi_face and, on the hull,
    /// area_voronoi_face_boundary).
    double voronoiFaceArea(const Edge& edge) const {
        std::array<Point, 16> few; // an edge has some 5 cells around it: no allocation for most
        std::vector<Point> many;
        std::size_t count = 0;
        auto circulator = tr_.incident_cells(edge), done = circulator;
        do {
            if (tr_.is_infinite(circulator)) return hullVoronoiFaceArea(edge);
            const Point& centre = dual_[std::size_t(circulator->info())];
            if (count == few.size()) many.assign(few.begin(), few.end());
            if (count < few.size())
                few[count] = centre;
            else
                many.push_back(centre);
            ++count;
        } while (++circulator != done);
        const Point* around = many.empty() ? few.data() : many.data();
        double area = 0;
        for (std::size_t i = 1; i + 1 < count; ++i)
            area += std::sqrt(CGAL::squared_area(around[0], around[i], around[i + 1]));
        return area;
    }

    double hullVoronoiFaceArea(const Edge& edge) const {
        const Vertex vi = edge.first->vertex(edge.second), vj = edge.first->vertex(edge.third);
        const Point& pi = vi->point();
        const Point& pj = vj->point();
        const Point m = CGAL::midpoint(pi, pj);
        double area = 0;
        auto circulator = tr_.incident_cells(edge), done = circulator;
        do {
            Cell cell = circulator;
            if (tr_.is_infinite(cell)) continue;
            Point c = dual_[std::size_t(cell->info())];
            const int i = cell->index(vi), j = cell->index(vj);
            const Point& pk = cell->vertex(CGAL::Triangulation_utils_3::next_around_edge(i, j))->point();
            const Point& pl = cell->vertex(CGAL::Triangulation_utils_3::next_around_edge(j, i))->point();
            if (tr_.tetrahedron(cell).has_on_unbounded_side(c)) {
                const Point corners[4] = {pi, pj, pk, pl};
                c = CGAL::centroid(corners, corners + 4);
            }
            area += std::sqrt(CGAL::squared_area(m, c, CGAL::circumcenter(pi, pj, pk)));
            area += std::sqrt(CGAL::squared_area(m, c, CGAL::circumcenter(pi, pj, pl)));
        } while (++circulator != done);
        return area;
    }

    static constexpr double kScreening = 0.1; // CGAL's lambda
    Triangulation& tr_;
    std::vector<Point> dual_; // circumcentre of each finite cell, by cell info()
};

} // namespace

struct PoissonFunction::Impl {
    Triangulation tr;
    std::size_t iterations = 0;
    double solverSeconds = 0;
};

PoissonFunction::PoissonFunction(const OrientedPoints& input, const PoissonOptions& options)
    : impl_(std::make_unique<Impl>()) {
    if (input.points.size() < 10) throw RemeshError("Poisson reconstruction needs at least 10 oriented points");
    std::vector<PointNormal> cloud;
    cloud.reserve(input.points.size());
    for (std::size_t i = 0; i < input.points.size(); ++i)
        cloud.emplace_back(toPoint(input.points[i]),
                           Vector(input.normals[i][0], input.normals[i][1], input.normals[i][2]));
    impl_->tr.insert(cloud.begin(), cloud.end(), PointMap(), NormalMap(), CGAL::Poisson_visitor());
    // CGAL inserts a first fraction of the points; if that fraction is flat, take more before
    // deciding that the input is (refinement and the solve need a 3D triangulation).
    while (impl_->tr.dimension() < 3 && impl_->tr.insert_fraction(CGAL::Poisson_visitor())) {}
    if (impl_->tr.dimension() < 3)
        throw RemeshError(
            fmt::format("the {} oriented points are {}: Poisson reconstruction needs points that span a volume",
                        input.points.size(), impl_->tr.dimension() == 2 ? "coplanar" : "collinear"));
    PoissonSystem system(impl_->tr);
    system.refine(options.radiusEdgeRatio);
    SparseRows a;
    Eigen::VectorXd b, x;
    system.assemble(a, b);
    // Bounded, unlike CGAL's default solver (Eigen's conjugate gradients at their defaults: 2n
    // iterations, machine-epsilon tolerance): past the bound the last iterate is kept, since a
    // nearly converged indicator function still contours well.
    const auto start = std::chrono::steady_clock::now();
    if (options.parallelSolve) {
        impl_->iterations =
            std::size_t(conjugateGradient(a, b, x, options.maxSolverIterations, options.solverTolerance));
    } else {
        // Eigen's ConjugateGradient over the lower triangle: the iteration of CGAL's default solver.
        Eigen::ConjugateGradient<SparseRows, Eigen::Lower> cg;
        cg.setMaxIterations(options.maxSolverIterations), cg.setTolerance(options.solverTolerance);
        x = cg.compute(a).solve(b);
        impl_->iterations = std::size_t(cg.iterations());
    }
    impl_->solverSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!x.allFinite()) throw RemeshError("the Poisson linear solver failed (non-finite solution): check the normals");
    system.store(x);
}

PoissonFunction::~PoissonFunction() = default;

namespace {

/// The function's value at p in cell c, with the arithmetic of CGAL's operator() (barycentric
/// coordinates from the inverse of the cell's edge matrix), so the values are the same.
double interpolate(const Triangulation& tr, Cell c, const Point& p) {
    if (tr.is_infinite(c)) return c->vertex((c->index(tr.infinite_vertex()) + 1) & 3)->f();
    const Point &pa = c->vertex(0)->point(), &pb = c->vertex(1)->point(), &pc = c->vertex(2)->point(),
                &pd = c->vertex(3)->point();
    Vector va = pa - pd, vb = pb - pd, vc = pc - pd, vp = p - pd;
    std::array<double, 9> i{};
    CGAL::internal::invert(va.x(), va.y(), va.z(), vb.x(), vb.y(), vb.z(), vc.x(), vc.y(), vc.z(), i[0], i[1], i[2],
                           i[3], i[4], i[5], i[6], i[7], i[8]);
    double a = i[0] * vp.x() + i[3] * vp.y() + i[6] * vp.z();
    double b = i[1] * vp.x() + i[4] * vp.y() + i[7] * vp.z();
    double d = i[2] * vp.x() + i[5] * vp.y() + i[8] * vp.z();
    double e = 1 - (a + b + d);
    return a * c->vertex(0)->f() + b * c->vertex(1)->f() + d * c->vertex(2)->f() + e * c->vertex(3)->f();
}

} // namespace

void PoissonFunction::evaluate(const std::vector<io::Vec3f>& points, std::vector<float>& values) const {
    values.resize(points.size());
    // Not CGAL's operator(): it keeps one walk hint for all callers (threads would fight over it)
    // and a lazily filled per-cell cache. Here each task walks the read-only triangulation from its
    // own hint; points come in lattice order, so consecutive walks are short. A point on a face
    // shared by two cells gets (nearly) the same value from either, but not the same bits, and the
    // cell a walk ends in depends on where it starts: the simple partitioner splits the range the
    // same way on every run, so the surface is bit-reproducible (the default partitioner made
    // remeshes of one validation scan differ by up to 0.07 mm, 24,425 of 65,858 vertices).
    const Triangulation& tr = impl_->tr;
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, points.size(), 4096),
        [&](const tbb::blocked_range<std::size_t>& r) {
        Cell hint;
        for (std::size_t k = r.begin(); k != r.end(); ++k) {
            Point p = toPoint(points[k]);
            hint = tr.locate(p, hint);
            values[k] = static_cast<float>(interpolate(tr, hint, p));
        }
        },
        tbb::simple_partitioner());
}

std::size_t PoissonFunction::solverIterations() const { return impl_->iterations; }
double PoissonFunction::solverSeconds() const { return impl_->solverSeconds; }
std::size_t PoissonFunction::delaunayVertices() const { return impl_->tr.number_of_vertices(); }

io::Mesh isotropicRemesh(const io::Mesh& mesh, double edgeLength, int iterations) {
    SurfaceMesh sm = toSurfaceMesh(mesh);
    PMP::isotropic_remeshing(faces(sm), edgeLength, sm, CGAL::parameters::number_of_iterations(iterations));
    sm.collect_garbage();
    return fromSurfaceMesh(sm);
}

struct SelfIntersectionTest::Impl {
    SurfaceMesh mesh;
};

SelfIntersectionTest::SelfIntersectionTest(const io::Mesh& mesh) : impl_(std::make_unique<Impl>()) {
    impl_->mesh = toSurfaceMesh(mesh);
}
SelfIntersectionTest::~SelfIntersectionTest() = default;

void SelfIntersectionTest::move(std::uint32_t vertex, const io::Vec3f& p) {
    impl_->mesh.point(SurfaceMesh::Vertex_index(vertex)) = toPoint(p);
}

std::vector<std::uint32_t> SelfIntersectionTest::crossingVertices(const std::vector<std::uint32_t>* triangles) const {
    const SurfaceMesh& sm = impl_->mesh;
    std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
    if (triangles) {
        std::vector<SurfaceMesh::Face_index> range; // faces were added in the triangles' order
        range.reserve(triangles->size());
        for (std::uint32_t t : *triangles) range.emplace_back(t);
        PMP::self_intersections<CGAL::Parallel_if_available_tag>(range, sm, std::back_inserter(pairs));
    } else {
        PMP::self_intersections<CGAL::Parallel_if_available_tag>(faces(sm), sm, std::back_inserter(pairs));
    }
    std::vector<std::uint32_t> out;
    for (const auto& [f, g] : pairs)
        for (SurfaceMesh::Face_index face : {f, g})
            for (SurfaceMesh::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(face), sm))
                out.push_back(std::uint32_t(v)); // points kept their order
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

bool selfIntersects(const io::Mesh& mesh) {
    SurfaceMesh sm = toSurfaceMesh(mesh);
    return PMP::does_self_intersect<CGAL::Parallel_if_available_tag>(sm);
}

} // namespace soma::remesh
