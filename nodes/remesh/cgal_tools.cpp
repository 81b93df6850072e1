// The only translation unit of the remesh family that includes CGAL (29 s and 1.5 GB to compile).
#include "nodes/remesh/cgal_tools.h"

#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Poisson_reconstruction_function.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/grid_simplify_point_set.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <limits>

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
int conjugateGradient(const SparseRows& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, int maxIterations, double tolerance) {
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

/// CGAL's default Poisson solver is conjugate gradients with Eigen's defaults (2n iterations,
/// machine-epsilon tolerance); this one is bounded, and accepts the last iterate when the bound
/// is hit, since a nearly converged indicator function still contours well.
struct BoundedConjugateGradient {
    using Matrix = CGAL::Eigen_sparse_symmetric_matrix<double>;
    using Vector = CGAL::Eigen_vector<double>;
    using NT = double;
    int maxIterations;
    double tolerance;
    std::size_t* iterations;

    bool parallel;
    double* seconds;

    bool linear_solver(const Matrix& A, const Vector& B, Vector& X, NT& D) {
        D = 1;
        auto start = std::chrono::steady_clock::now();
        Eigen::VectorXd x;
        if (parallel) {
            // CGAL stores only the lower triangle of the symmetric matrix; rows of the full one
            // let each thread compute its share of the product.
            SparseRows full = A.eigen_object().selfadjointView<Eigen::Lower>();
            *iterations = static_cast<std::size_t>(conjugateGradient(full, B, x, maxIterations, tolerance));
        } else {
            Eigen::ConjugateGradient<Matrix::EigenType, Eigen::Lower> cg;
            cg.setMaxIterations(maxIterations), cg.setTolerance(tolerance);
            cg.compute(A.eigen_object());
            x = cg.solve(B);
            *iterations = static_cast<std::size_t>(cg.iterations());
        }
        X = x;
        *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return X.allFinite();
    }
};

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
    if (!PMP::is_polygon_soup_a_polygon_mesh(faces)) throw RemeshError("mesh is not an oriented 2-manifold: cannot build a halfedge mesh");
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

OrientedPoints thinOnGrid(const OrientedPoints& input, double spacing) {
    if (!(spacing > 0) || input.points.empty()) return input;
    std::vector<std::pair<Point, std::size_t>> indexed;
    indexed.reserve(input.points.size());
    for (std::size_t i = 0; i < input.points.size(); ++i) indexed.emplace_back(toPoint(input.points[i]), i);
    auto removed = CGAL::grid_simplify_point_set(
        indexed, spacing, CGAL::parameters::point_map(CGAL::First_of_pair_property_map<std::pair<Point, std::size_t>>()));
    indexed.erase(removed, indexed.end());
    std::sort(indexed.begin(), indexed.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    OrientedPoints out;
    out.points.reserve(indexed.size()), out.normals.reserve(indexed.size());
    for (const auto& [point, i] : indexed) out.points.push_back(input.points[i]), out.normals.push_back(input.normals[i]);
    return out;
}

struct PoissonFunction::Impl {
    std::unique_ptr<Function> function;
    std::size_t iterations = 0;
    double solverSeconds = 0;
};

PoissonFunction::PoissonFunction(const OrientedPoints& input, const PoissonOptions& options) : impl_(std::make_unique<Impl>()) {
    if (input.points.size() < 10) throw RemeshError("Poisson reconstruction needs at least 10 oriented points");
    std::vector<PointNormal> cloud;
    cloud.reserve(input.points.size());
    for (std::size_t i = 0; i < input.points.size(); ++i)
        cloud.emplace_back(toPoint(input.points[i]), Vector(input.normals[i][0], input.normals[i][1], input.normals[i][2]));
    impl_->function = std::make_unique<Function>(cloud.begin(), cloud.end(), PointMap(), NormalMap());
    BoundedConjugateGradient solver{options.maxSolverIterations, options.solverTolerance, &impl_->iterations, options.parallelSolve,
                                    &impl_->solverSeconds};
    if (!impl_->function->compute_implicit_function(solver))
        throw RemeshError("the Poisson linear solver failed (non-finite solution): check the normals");
}

PoissonFunction::~PoissonFunction() = default;

namespace {

/// The function's value at p in cell c, with the arithmetic of CGAL's operator() (barycentric
/// coordinates from the inverse of the cell's edge matrix), so the values are the same.
double interpolate(const Function::Triangulation& tr, Function::Cell_handle c, const Point& p) {
    if (tr.is_infinite(c)) return c->vertex((c->index(tr.infinite_vertex()) + 1) & 3)->f();
    const Point &pa = c->vertex(0)->point(), &pb = c->vertex(1)->point(), &pc = c->vertex(2)->point(), &pd = c->vertex(3)->point();
    Vector va = pa - pd, vb = pb - pd, vc = pc - pd, vp = p - pd;
    std::array<double, 9> i{};
    CGAL::internal::invert(va.x(), va.y(), va.z(), vb.x(), vb.y(), vb.z(), vc.x(), vc.y(), vc.z(), i[0], i[1], i[2], i[3], i[4], i[5],
                           i[6], i[7], i[8]);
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
    const Function::Triangulation& tr = impl_->function->tr();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        Function::Cell_handle hint;
        for (std::size_t k = r.begin(); k != r.end(); ++k) {
            Point p = toPoint(points[k]);
            hint = tr.locate(p, hint);
            values[k] = static_cast<float>(interpolate(tr, hint, p));
        }
    }, tbb::simple_partitioner());
}

std::size_t PoissonFunction::solverIterations() const { return impl_->iterations; }
double PoissonFunction::solverSeconds() const { return impl_->solverSeconds; }
std::size_t PoissonFunction::delaunayVertices() const { return impl_->function->tr().number_of_vertices(); }

io::Mesh isotropicRemesh(const io::Mesh& mesh, double edgeLength, int iterations) {
    SurfaceMesh sm = toSurfaceMesh(mesh);
    PMP::isotropic_remeshing(faces(sm), edgeLength, sm, CGAL::parameters::number_of_iterations(iterations));
    sm.collect_garbage();
    return fromSurfaceMesh(sm);
}

std::vector<std::uint32_t> selfIntersectionVertices(const io::Mesh& mesh) {
    SurfaceMesh sm = toSurfaceMesh(mesh);
    std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
    PMP::self_intersections<CGAL::Parallel_if_available_tag>(faces(sm), sm, std::back_inserter(pairs));
    std::vector<std::uint32_t> out;
    for (const auto& [f, g] : pairs)
        for (SurfaceMesh::Face_index face : {f, g})
            for (SurfaceMesh::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(face), sm)) out.push_back(std::uint32_t(v)); // points kept their order
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

bool selfIntersects(const io::Mesh& mesh) {
    SurfaceMesh sm = toSurfaceMesh(mesh);
    return PMP::does_self_intersect<CGAL::Parallel_if_available_tag>(sm);
}

} // namespace soma::remesh
