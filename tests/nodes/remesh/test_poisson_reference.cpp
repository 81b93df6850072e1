// remesh.poisson assembles CGAL's Poisson system itself, on all threads (nodes/remesh/cgal_tools.cpp).
// The truth here is CGAL's own Poisson_reconstruction_function on the same oriented points: the
// two implicit functions must agree up to rounding and the solver's tolerance.
#include "hw/phantoms.h"
#include "geometry/mesh_geometry.h"
#include "nodes/remesh/cgal_tools.h"

#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Poisson_reconstruction_function.h>
#include <CGAL/property_map.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <utility>
#include <vector>

namespace soma::test {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using PointNormal = std::pair<Kernel::Point_3, Kernel::Vector_3>;

TEST(PoissonReference, SameFunctionAsCgalsPoissonReconstructionFunction) {
    // An ellipsoid (semi-axes 12, 8, 5 cm) with its exact vertex normals, ~10k points.
    const io::Mesh shape = hw::ellipsoid(0.12, 0.08, 0.05, 5);
    const remesh::OrientedPoints input{shape.positions, geometry::vertexNormals(shape)};
    remesh::PoissonOptions options; // CGAL's refinement bound (2.5), tolerance 1e-6
    const remesh::PoissonFunction ours(input, options);

    std::vector<PointNormal> cloud;
    for (std::size_t i = 0; i < input.points.size(); ++i)
        cloud.emplace_back(Kernel::Point_3(input.points[i][0], input.points[i][1], input.points[i][2]),
                           Kernel::Vector_3(input.normals[i][0], input.normals[i][1], input.normals[i][2]));
    CGAL::Poisson_reconstruction_function<Kernel> cgal(cloud.begin(), cloud.end(),
                                                       CGAL::First_of_pair_property_map<PointNormal>(),
                                                       CGAL::Second_of_pair_property_map<PointNormal>());
    using Solver = Eigen::ConjugateGradient<CGAL::Eigen_sparse_symmetric_matrix<double>::EigenType, Eigen::Lower>;
    CGAL::Eigen_solver_traits<Solver> solver;
    solver.solver().setTolerance(options.solverTolerance);
    solver.solver().setMaxIterations(options.maxSolverIterations);
    ASSERT_TRUE(cgal.compute_implicit_function(solver));
    EXPECT_EQ(ours.delaunayVertices(), cgal.tr().number_of_vertices()); // the same refinement

    // A 24^3 lattice over the box 1.3 times the ellipsoid's, inside and outside.
    std::vector<io::Vec3f> samples;
    for (int i = 0; i < 24; ++i)
        for (int j = 0; j < 24; ++j)
            for (int k = 0; k < 24; ++k)
                samples.push_back({float(1.3 * 0.12 * (i / 11.5 - 1)), float(1.3 * 0.08 * (j / 11.5 - 1)),
                                   float(1.3 * 0.05 * (k / 11.5 - 1))});
    std::vector<float> values;
    ours.evaluate(samples, values);
    double range = 0, worst = 0;
    for (std::size_t s = 0; s < samples.size(); ++s) {
        const double reference = cgal(Kernel::Point_3(samples[s][0], samples[s][1], samples[s][2]));
        range = std::max(range, std::abs(reference));
        worst = std::max(worst, std::abs(double(values[s]) - reference));
    }
    ASSERT_GT(range, 0);
    std::cout << "largest difference from CGAL's function: " << worst / range << " of its range\n";
    // The solve stops at a relative residual of 1e-6 on both sides; the float output rounds at 6e-8.
    EXPECT_LT(worst / range, 1e-5) << "largest difference " << worst << " of a range " << range;
}

} // namespace
} // namespace soma::test
