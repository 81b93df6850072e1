// Robustness to holes (the thesis, Figure 21): removing half of a mesh's faces at random halves
// the projected area everywhere but leaves the JMAPT's maxima where they were. Shared data: the
// Stanford armadillo and the MakeHuman body (skipped, saying so, when ../shared/data is absent).
#include "tests/vdb/apt_test_util.h"

#include "io/mesh_io.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numeric>

using namespace soma;

namespace {

std::string sharedData() {
    if (const char* env = std::getenv("SOMA_SHARED_DATA"))
        if (std::filesystem::is_directory(env)) return env;
    return std::filesystem::is_directory(SOMA_SHARED_DATA) ? SOMA_SHARED_DATA : "";
}

/// The mesh with a random half of its faces removed (exactly floor(n / 2) kept); faces keep
/// their winding, so inward projection stays right.
io::Mesh withHalfTheFacesRemoved(io::Mesh mesh, unsigned seed) {
    std::vector<std::size_t> order(mesh.triangles.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), std::mt19937(seed));
    std::vector<io::Triangle> kept;
    for (std::size_t i = 0; i < order.size() / 2; ++i) kept.push_back(mesh.triangles[order[i]]);
    mesh.triangles = std::move(kept);
    return mesh;
}

double signedVolume(const io::Mesh& mesh) {
    double volume = 0;
    for (const io::Triangle& t : mesh.triangles) {
        const auto& a = mesh.positions[t[0]];
        const auto& b = mesh.positions[t[1]];
        const auto& c = mesh.positions[t[2]];
        volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                   a[2] * (b[0] * c[1] - b[1] * c[0])) /
                  6;
    }
    return volume;
}

openvdb::FloatGrid::Ptr jmaptOf(const io::Mesh& mesh, double voxel, const std::vector<double>& radii) {
    return vdb::multiscaleAreaProjection(test::samplesOf(mesh, voxel / 2), radii, test::settings(voxel), false).jmapt;
}

struct MaximaShift {
    std::size_t compared = 0, withinOneVoxel = 0; ///< one voxel: the same voxel or one of its 26 neighbours
    double meanShift = 0, worstShift = 0;         ///< Euclidean, voxels
};

/// "The maxima" of a JMAPT are its strongest local maxima (26 neighbours), no two closer than
/// `separation` voxels. The `count` maxima of the intact mesh are each matched to the nearest of
/// the 2 x `count` maxima of the holed mesh (holes lower the values unevenly, so ranks may swap).
MaximaShift shiftOfMaxima(const openvdb::FloatGrid& intact, const openvdb::FloatGrid& holed, std::size_t count,
                          double separation) {
    auto reference = test::strongestSeparated(test::localMaxima(intact, 0.0), count, separation);
    auto candidates = test::strongestSeparated(test::localMaxima(holed, 0.0), 2 * count, separation);
    MaximaShift shift;
    for (const test::LocalMaximum& m : reference) {
        double best = 1e9;
        int chebyshev = 1 << 20;
        for (const test::LocalMaximum& c : candidates) {
            const openvdb::Coord d = c.ijk - m.ijk;
            const double e = d.asVec3d().length();
            if (e < best) best = e, chebyshev = std::max({std::abs(d.x()), std::abs(d.y()), std::abs(d.z())});
        }
        ++shift.compared;
        shift.withinOneVoxel += chebyshev <= 1;
        shift.meanShift += best / static_cast<double>(reference.size());
        shift.worstShift = std::max(shift.worstShift, best);
    }
    return shift;
}

void expectMaximaStay(const char* what, const io::Mesh& mesh, double voxel, const std::vector<double>& radii) {
    const auto intact = jmaptOf(mesh, voxel, radii);
    const std::size_t count = 10;
    for (unsigned seed : {1u, 2u}) {
        const auto holed = jmaptOf(withHalfTheFacesRemoved(mesh, seed), voxel, radii);
        const MaximaShift s = shiftOfMaxima(*intact, *holed, count, 3.0);
        std::printf(
            "%s, half the faces removed (seed %u): %zu of %zu maxima within one voxel, shift mean %.2f, worst %.2f "
            "voxels; peak %.3f -> %.3f\n",
            what, seed, s.withinOneVoxel, s.compared, s.meanShift, s.worstShift, test::maximum(*intact).first,
            test::maximum(*holed).first);
        EXPECT_EQ(s.compared, count) << what;
        EXPECT_GE(s.withinOneVoxel, count - 1) << what << " seed " << seed;
        EXPECT_LE(s.worstShift, 2.5) << what << " seed " << seed
                                     << ": a maximum moved along a ridge by more than 2 voxels";
    }
}

std::vector<double> radiiFrom(double from, double to, double step) {
    std::vector<double> r;
    for (double x = from; x <= to + 1e-9; x += step) r.push_back(x);
    return r;
}

} // namespace

TEST(AptHoles, RemovingHalfTheFacesLeavesTheArmadillosJmaptMaximaInPlace) {
    const std::string data = sharedData();
    if (data.empty()) GTEST_SKIP() << "shared data not found at " SOMA_SHARED_DATA " (or $SOMA_SHARED_DATA)";
    // Model units, taken as metres: about 0.85 x 1.0 x 0.75 high/wide/deep.
    const io::Mesh armadillo = io::readMesh(data + "/armadillo/armadillo.obj");
    ASSERT_GT(signedVolume(armadillo), 0.0) << "outward wound, as inward projection needs";
    expectMaximaStay("armadillo", armadillo, 0.02, radiiFrom(0.04, 0.16, 0.02));
}

TEST(AptHoles, RemovingHalfTheFacesLeavesABodysJmaptMaximaInPlace) {
    const std::string data = sharedData();
    if (data.empty()) GTEST_SKIP() << "shared data not found at " SOMA_SHARED_DATA " (or $SOMA_SHARED_DATA)";
    io::ReadOptions options; // the skin: the OBJ group `body`, decimetres, y up
    options.units = io::LengthUnit::Decimetre, options.up = io::UpAxis::Y, options.objGroups = {"body"};
    const io::Mesh body = io::readMesh(data + "/makehuman/base.obj", options); // 1.67 m, watertight
    ASSERT_GT(signedVolume(body), 0.0) << "outward wound, as inward projection needs";
    expectMaximaStay("MakeHuman body", body, 0.02, radiiFrom(0.04, 0.16, 0.02));
}
