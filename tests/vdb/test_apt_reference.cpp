// Brute force: equation (1) evaluated sample by sample at every voxel, against the tool.
#include "tests/vdb/apt_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace soma;
using vdb::ProjectionKernel;
using vdb::ProjectionSide;

namespace {

std::vector<openvdb::Vec3d> projections(const vdb::SurfaceSamples& s, std::size_t i, double R, ProjectionSide side) {
    openvdb::Vec3d p(s.positions[i]), n(s.normals[i]);
    std::vector<openvdb::Vec3d> q;
    if (side != ProjectionSide::Outward) q.push_back(p - R * n);
    if (side != ProjectionSide::Inward) q.push_back(p + R * n);
    return q;
}

/// Volume fraction of the unit cell at integer offset `o` inside the ball of radius rho around
/// the origin, by a plain 3D midpoint rule (independent of the tool's row integration).
double cellInBall(const openvdb::Coord& o, double rho) {
    constexpr int n = 40;
    int inside = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            for (int c = 0; c < n; ++c) {
                double x = o.x() - 0.5 + (a + 0.5) / n, y = o.y() - 0.5 + (b + 0.5) / n,
                       z = o.z() - 0.5 + (c + 0.5) / n;
                inside += x * x + y * y + z * z <= rho * rho;
            }
    return double(inside) / (n * n * n);
}

struct Case {
    ProjectionKernel kernel;
    ProjectionSide side;
};

} // namespace

// The discretised definition the tool implements: each sample's area is binned to the voxel its
// projection falls in and spread over that cell; the sphere kernel then counts the part of each
// cell inside the ball (the Gaussian, the bin at its centre). Every bin against every voxel.
TEST(AptReference, BruteForceOfTheDiscretisedDefinitionMatches) {
    const double voxel = 0.005, R = 0.03, c = 0.5, sigma = c * R, rho = sigma / voxel;
    io::Mesh mesh = test::flipHalf(hw::ellipsoid(0.05, 0.04, 0.03, 2), 3); // flipped: the sides differ
    auto samples = test::samplesOf(mesh, voxel);
    std::map<openvdb::Coord, double> cellWeight; // by offset, divided by min(1, ball volume) as the tool does
    const int reach = int(std::ceil(rho + 0.5));
    const double norm = 1.0 / std::min(1.0, 4.0 / 3 * M_PI * rho * rho * rho);
    for (auto kase :
         {Case{ProjectionKernel::Sphere, ProjectionSide::Inward}, Case{ProjectionKernel::Sphere, ProjectionSide::Both},
          Case{ProjectionKernel::Gaussian, ProjectionSide::Outward},
          Case{ProjectionKernel::Gaussian, ProjectionSide::Both}}) {
        SCOPED_TRACE(::testing::Message() << "kernel " << int(kase.kernel) << " side " << int(kase.side));
        auto grid = vdb::areaProjection(samples, R, test::settings(voxel, kase.kernel, kase.side, c));
        std::map<openvdb::Coord, double> bins;
        for (std::size_t i = 0; i < samples.size(); ++i)
            for (const auto& q : projections(samples, i, R, kase.side))
                bins[openvdb::Coord::round(q / voxel)] += samples.areas[i];
        const double g = std::sqrt(2 / M_PI) * rho;
        const int greach = int(std::ceil(4 * g));
        openvdb::CoordBBox box;
        for (const auto& [ijk, a] : bins) box.expand(ijk);
        box.expand(kase.kernel == ProjectionKernel::Sphere ? reach : greach);
        double worst = 0, peak = 0;
        for (auto it = box.begin(); it; ++it) {
            double ref = 0;
            for (const auto& [ijk, a] : bins) {
                openvdb::Coord o = ijk - *it;
                if (kase.kernel == ProjectionKernel::Sphere) {
                    if (std::abs(o.x()) > reach || std::abs(o.y()) > reach || std::abs(o.z()) > reach) continue;
                    auto w = cellWeight.find(o);
                    if (w == cellWeight.end()) w = cellWeight.emplace(o, cellInBall(o, rho) * norm).first;
                    ref += a * w->second;
                } else {
                    if (std::abs(o.x()) > greach || std::abs(o.y()) > greach || std::abs(o.z()) > greach) continue;
                    ref += a * std::exp(-0.5 * openvdb::Vec3d(o.asVec3d()).lengthSqr() / (g * g));
                }
            }
            ref /= 4 * M_PI * R * R;
            double got = grid->getConstAccessor().getValue(*it);
            worst = std::max(worst, std::abs(got - ref));
            peak = std::max(peak, ref);
        }
        ASSERT_GT(peak, 0.1);
        // Sphere kernel: the tool integrates cells exactly along x with 16 x 16 sub-samples across,
        // the reference counts 40^3 points; the Gaussian is the same sum in both.
        EXPECT_LT(worst / peak, kase.kernel == ProjectionKernel::Sphere ? 2e-3 : 1e-5) << "peak " << peak;
    }
}

// Equation (1) literally: exact projected points against a ball around each voxel centre. The
// tool's binning moves a projection by at most half a voxel, so they agree in the large.
TEST(AptReference, LiteralEquationOneAgreesInTheLarge) {
    const double voxel = 0.005, R = 0.04, c = 0.5, sigma = c * R;
    io::Mesh mesh = hw::ellipsoid(0.05, 0.04, 0.035, 2);
    auto samples = test::samplesOf(mesh, voxel);
    auto grid =
        vdb::areaProjection(samples, R, test::settings(voxel, ProjectionKernel::Sphere, ProjectionSide::Inward, c));
    std::vector<openvdb::Vec3d> q;
    for (std::size_t i = 0; i < samples.size(); ++i) q.push_back(projections(samples, i, R, ProjectionSide::Inward)[0]);
    openvdb::CoordBBox box;
    for (const auto& p : q) box.expand(openvdb::Coord::round(p / voxel));
    box.expand(int(std::ceil(sigma / voxel)) + 1);
    double l1 = 0, norm1 = 0, refPeak = 0, gotPeak = 0;
    for (auto it = box.begin(); it; ++it) {
        openvdb::Vec3d x = (*it).asVec3d() * voxel;
        double ref = 0;
        for (std::size_t i = 0; i < q.size(); ++i)
            if ((q[i] - x).lengthSqr() <= sigma * sigma) ref += samples.areas[i];
        ref /= 4 * M_PI * R * R;
        double got = grid->getConstAccessor().getValue(*it);
        l1 += std::abs(got - ref);
        norm1 += ref;
        refPeak = std::max(refPeak, ref);
        gotPeak = std::max(gotPeak, got);
    }
    EXPECT_LT(l1 / norm1, 0.05);
    EXPECT_NEAR(gotPeak, refPeak, 0.03 * refPeak);
    std::printf("literal eq. (1): L1 relative difference %.4f, peaks %.4f (tool) vs %.4f\n", l1 / norm1, gotPeak,
                refPeak);
}
