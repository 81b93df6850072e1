#pragma once
/// \file cgal_tools.h
/// \brief The CGAL parts of remeshing, behind plain types so that only cgal_tools.cpp pays
/// CGAL's compile cost: normal estimation and orientation (jet fitting + minimum spanning tree),
/// the Poisson implicit function (Kazhdan, Bolitho and Hoppe 2006, CGAL's Delaunay-refined
/// variant), isotropic remeshing and the self-intersection test.

#include "io/mesh.h"

#include <cstddef>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

namespace soma::remesh {

class RemeshError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct OrientedPoints {
    std::vector<io::Vec3f> points;  ///< m
    std::vector<io::Vec3f> normals; ///< unit, pointing out of the body
};

/// \brief Normals by jet fitting over `neighbours` nearest points, oriented by propagation along a
/// minimum spanning tree (Hoppe 1992), then flipped as a whole if most point inward (from the
/// centroid). Points that the tree cannot reach are dropped; `dropped` says how many.
/// \param points     the cloud, metres
/// \param neighbours k for the jet fit and the tree
/// \param dropped    receives the number of points dropped when not null
/// \throw RemeshError for no more than `neighbours` points, or when no point could be oriented
OrientedPoints estimateNormals(const std::vector<io::Vec3f>& points, int neighbours, std::size_t* dropped = nullptr);

/// A surface's second-order Monge form at a point: over its tangent plane at `origin` the
/// surface lies at the height (k1 u^2 + k2 v^2) / 2 along `normal`, u along d1 and v along d2.
struct MongePatch {
    io::Vec3f origin;         ///< m, on the fitted surface
    io::Vec3f d1, d2, normal; ///< unit, a direct frame
    double k1 = 0, k2 = 0;    ///< principal curvatures, 1/m; negative where the surface bends away from `normal`
    /// \brief The patch's signed height under `p`: p's offset along the normal minus the surface's
    ///        height over p's projection on the tangent plane (m; negative below the surface).
    double heightAbove(const io::Vec3f& p) const;
};

/// \brief The Monge form at `points[0]` of a degree-2 jet fitted to `points` (CGAL's
/// Monge_via_jet_fitting, Cazals and Pouget 2005), its normal turned toward `outward`.
/// \param points  metres; the fit is made at the first, which need not be a sample of the surface
/// \param outward any vector on the side the normal must face
/// \return nullopt for fewer than 6 points or a degenerate fit (points along a curve)
std::optional<MongePatch> fitMongePatch(const std::vector<io::Vec3f>& points, const io::Vec3f& outward);

/// \brief One point per cell of a `spacing` grid (CGAL's grid_simplify_point_set): the input of a
/// Poisson solve needs no more points than its contouring step resolves, and the Delaunay
/// refinement and the solve cost grow with the point count. Order is kept.
/// \param input   oriented points, metres
/// \param spacing the grid's cell, metres; not positive: the input comes back as it is
OrientedPoints thinOnGrid(const OrientedPoints& input, double spacing);

struct PoissonOptions {
    /// Delaunay refinement's bound on a tetrahedron's circumradius over its shortest edge (CGAL's
    /// 2.5): a looser bound inserts fewer Steiner points, faster but not always as accurate
    /// (docs/remesh.md: 3.0 is about 18% faster).
    double radiusEdgeRatio = 2.5;
    int maxSolverIterations = 1000; ///< conjugate-gradient iterations (a bound, not a target)
    double solverTolerance = 1e-6;  ///< relative residual
    /// false: Eigen's serial ConjugateGradient (Jacobi preconditioner, the lower triangle), the
    /// same iteration as CGAL's default solver, with the same bounds; the benchmark's baseline.
    bool parallelSolve = true;
};

/// The Poisson indicator function of oriented points: negative inside, 0 on the surface
/// (CGAL shifts it so that its median over the input points is 0), positive outside.
class PoissonFunction {
public:
    /// \brief Inserts the points in a Delaunay triangulation, refines it and solves the Poisson
    /// equation for the indicator function.
    /// Throws RemeshError when there are too few points or the solver fails.
    /// \param input   oriented points, metres, unit outward normals
    /// \param options refinement bound and solver settings
    /// \throw RemeshError for fewer than 10 points, points that are coplanar or collinear, or a
    ///        non-finite solution
    PoissonFunction(const OrientedPoints& input, const PoissonOptions& options);
    ~PoissonFunction();
    PoissonFunction(const PoissonFunction&) = delete;
    PoissonFunction& operator=(const PoissonFunction&) = delete;

    /// \brief Values at many points, in parallel (one hint per thread over the shared
    /// triangulation); bit-reproducible for the same points.
    /// \param points where to evaluate, metres
    /// \param values receives one value per point (resized)
    void evaluate(const std::vector<io::Vec3f>& points, std::vector<float>& values) const;
    /// \brief The conjugate-gradient iterations the solve took.
    std::size_t solverIterations() const; ///< used by the solve
    /// \brief Seconds of the linear solve.
    double solverSeconds() const; ///< wall time of the linear solve alone
    /// \brief Vertices of the refined Delaunay triangulation (input and Steiner points).
    std::size_t delaunayVertices() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// \brief Isotropic remeshing (Botsch and Kobbelt 2004, CGAL PMP) of a closed mesh to `edgeLength`
/// m; the result stays closed. Per-vertex attributes are not carried over.
/// \param mesh       an oriented 2-manifold triangle mesh, metres
/// \param edgeLength the target edge, metres
/// \param iterations CGAL's remeshing iterations
/// \throw RemeshError when the mesh is not an oriented 2-manifold
io::Mesh isotropicRemesh(const io::Mesh& mesh, double edgeLength, int iterations);

/// \brief True when two non-adjacent triangles intersect (CGAL PMP, exact predicates).
/// \param mesh an oriented 2-manifold triangle mesh
/// \throw RemeshError when the mesh is not an oriented 2-manifold
bool selfIntersects(const io::Mesh& mesh);
/// Self-intersection tests (CGAL PMP, exact predicates) of one triangle mesh whose vertices move
/// between tests: the halfedge mesh is built once.
class SelfIntersectionTest {
public:
    /// \brief Builds the halfedge mesh of `mesh` (copied: `mesh` need not outlive the test).
    /// \param mesh an oriented 2-manifold triangle mesh
    /// \throw RemeshError when the mesh is not an oriented 2-manifold
    explicit SelfIntersectionTest(const io::Mesh& mesh);
    ~SelfIntersectionTest();
    SelfIntersectionTest(const SelfIntersectionTest&) = delete;
    SelfIntersectionTest& operator=(const SelfIntersectionTest&) = delete;

    /// \brief Moves one vertex of the tested mesh.
    /// \param vertex   an index of the mesh the test was built from
    /// \param position its new position, metres
    void move(std::uint32_t vertex, const io::Vec3f& position);
    /// \brief The vertices of every triangle that intersects a non-adjacent one, sorted, unique; with
    /// `triangles`, only pairs of those triangles are tested.
    /// \param triangles triangle indices to test among; null: every pair of the mesh
    std::vector<std::uint32_t> crossingVertices(const std::vector<std::uint32_t>* triangles = nullptr) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace soma::remesh
