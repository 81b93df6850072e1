// Hessian from second central differences and Frangi vesselness against analytic fields.
#include "vdb/vesselness.h"

#include "tests/vdb/vdb_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace soma::vdb {
namespace {

using openvdb::Coord;
using openvdb::Vec3d;

using cass::test::denseField;

TEST(Hessian, ExactOnAQuadratic) {
    // f = x^2 + 2 y^2 + 3 x y - z^2 (m): H = [[2, 3, 0], [3, 4, 0], [0, 0, -2]], exact for central differences.
    auto grid = denseField(
        12, 0.1, [](const Vec3d& p) { return p.x() * p.x() + 2 * p.y() * p.y() + 3 * p.x() * p.y() - p.z() * p.z(); });
    const auto H = hessianAt(*grid, Coord(5, 6, 4));
    const double expect[3][3] = {{2, 3, 0}, {3, 4, 0}, {0, 0, -2}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(H(i, j), expect[i][j], 1e-3) << i << j;
}

TEST(Vesselness, HighAlongATubeLowOnABlobWithTheTubeDirection) {
    const double h = 0.01, s = 0.03;
    const Vec3d a(0.05, 0.05, 0.2), d = Vec3d(1, 1, 0.3).unitSafe(), blob(0.3, 0.08, 0.1);
    auto grid = denseField(40, h, [&](const Vec3d& p) {
        const Vec3d q = p - a;
        const double r2 = (q - q.dot(d) * d).lengthSqr();
        return std::exp(-r2 / (2 * s * s)) + std::exp(-(p - blob).lengthSqr() / (2 * s * s));
    });
    auto v = frangiVesselness(*grid);
    const Vec3d onAxis = a + 0.2 * d;
    const Coord c = v.vesselness->transform().worldToIndexCellCentered(onAxis);
    const double tube = v.vesselness->tree().getValue(c);
    const double atBlob = v.vesselness->tree().getValue(v.vesselness->transform().worldToIndexCellCentered(blob));
    const Vec3d dir(v.direction->tree().getValue(c));
    std::printf("vesselness on the tube axis %.3f, at the blob centre %.3f, |cos| to the axis %.4f\n", tube, atBlob,
                std::abs(dir.dot(d)));
    // Closed forms with a = b = 0.5 and c = half the blob's |H| = sqrt(3) / s^2 / 2: on the tube's axis
    // Ra = 1, Rb = 0, S = sqrt(2) / s^2; at the blob's centre Ra = Rb = 1, S = 2c.
    const double tubeExact = (1 - std::exp(-2.0)) * (1 - std::exp(-4.0 / 3.0));
    const double blobExact = (1 - std::exp(-2.0)) * std::exp(-2.0) * (1 - std::exp(-2.0));
    EXPECT_NEAR(tube, tubeExact, 0.05 * tubeExact); // the voxel is up to 0.9 voxel off the axis
    EXPECT_NEAR(atBlob, blobExact, 0.05 * blobExact);
    EXPECT_LT(atBlob, 0.2 * tube);
    EXPECT_GT(std::abs(dir.dot(d)), 0.98);
}

TEST(Vesselness, ZeroWhereTheStencilLeavesTheActiveVoxels) {
    // A tube in a sparse grid with holes punched along its axis: wherever one of the 27 stencil
    // voxels is inactive, the background would read as a cliff, so the vesselness must be 0 there
    // and the direction inactive. (An erosion over the 6 face neighbours only fails: 229 voxels.)
    const double h = 0.01, s = 0.03;
    const Vec3d a(0.05, 0.05, 0.2), d = Vec3d(1, 1, 0.3).unitSafe();
    auto grid = denseField(40, h, [&](const Vec3d& p) {
        const Vec3d q = p - a;
        return std::exp(-(q - q.dot(d) * d).lengthSqr() / (2 * s * s));
    });
    for (int n = 0; n < 20; ++n)
        grid->tree().setValueOff(grid->transform().worldToIndexCellCentered(a + 0.015 * n * d)); // on the axis
    auto v = frangiVesselness(*grid);
    auto acc = grid->getConstAccessor();
    std::size_t interior = 0, positive = 0, wrong = 0;
    for (auto it = v.vesselness->cbeginValueOn(); it; ++it) {
        bool whole = true;
        for (int i = -1; i <= 1; ++i)
            for (int j = -1; j <= 1; ++j)
                for (int k = -1; k <= 1; ++k) whole = whole && acc.isValueOn(it.getCoord().offsetBy(i, j, k));
        interior += whole, positive += *it > 0;
        wrong += !whole && (*it != 0 || v.direction->tree().isValueOn(it.getCoord()));
    }
    EXPECT_EQ(wrong, 0u);
    EXPECT_GT(interior, 10000u);
    EXPECT_GT(positive, 1000u);
}

} // namespace
} // namespace soma::vdb
