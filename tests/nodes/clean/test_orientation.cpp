// clean.scan's orientation step (nodes/clean/orientation.h): exports whose patches are wound
// inward come out wound like their closed source, patch by patch or welded into one piece.
#include "tests/io/io_test_util.h"
#include "hw/scanner/scan_export.h"
#include "hw/subjects/body.h"
#include "io/mesh_io.h"
#include "geometry/mesh_geometry.h"
#include "nodes/clean/orientation.h"
#include "nodes/clean/scan_cleaning.h"

#include <gtest/gtest.h>

#include <map>

namespace soma::test {
namespace {

/// Share of `scan`'s area wound as `source` is (the truth's outward normals, looked up by the
/// exact vertex positions the export kept).
double shareWoundLikeSource(const io::Mesh& scan, const io::Mesh& source) {
    const std::vector<io::Vec3f> normals = geometry::vertexNormals(source);
    std::map<std::array<float, 3>, io::Vec3f> outward;
    for (std::size_t v = 0; v < source.positions.size(); ++v) outward[source.positions[v]] = normals[v];
    double agree = 0, total = 0;
    for (const io::Triangle& t : scan.triangles) {
        const io::Vec3f n = geometry::triangleNormal(scan, t);
        double dot = 0;
        for (std::uint32_t v : t) {
            const auto it = outward.find(scan.positions[v]);
            if (it == outward.end()) continue;
            for (int k = 0; k < 3; ++k) dot += n[k] * it->second[k];
        }
        const double a = geometry::triangleArea(scan, t);
        total += a, agree += dot > 0 ? a : 0;
    }
    return total > 0 ? agree / total : 0;
}

void expectTurnedOutward(const io::Mesh& source, const std::string& name) {
    hw::ExportDefects d;
    d.holes = 8, d.patches = 30, d.flippedShare = 0.4;
    const hw::ExportedScan exported = hw::exportScan(source, d, 5);
    ASSERT_GE(exported.flippedPatches, 12u);
    EXPECT_LT(shareWoundLikeSource(exported.mesh, source), 0.8)
        << name << ": the export is not scrambled enough to test";
    for (double weld : {0.0, 1e-5}) { // 0: the patches stay apart and vote alone; 1e-5: welded into one piece
        clean::CleanOptions o;
        o.weldTolerance = weld, o.removeFloor = false;
        const clean::CleanResult r = clean::cleanScan(exported.mesh, o);
        const double share = shareWoundLikeSource(r.mesh, source);
        std::string note;
        for (const clean::CleanStep& s : r.steps)
            if (s.step == "orientation") note = s.note;
        EXPECT_GT(share, 0.995) << name << ", weld " << weld << ": " << note;
    }
}

TEST(Orientation, ExportedBodyPatchesWoundInwardAreTurnedOutward) {
    for (const char* preset : {"female-obese", "male-athletic"}) {
        const hw::Subject s = hw::makeBodySubject(hw::bodyPreset(preset), hw::posePreset("arms-relaxed"), {0.008, 3});
        expectTurnedOutward(s.mesh, preset);
    }
}

TEST(Orientation, ScapePosesWoundInwardAreTurnedOutward) {
    REQUIRE_REAL_DATA(real);
    for (const char* pose : {"000", "020", "040"}) {
        io::ReadOptions options;
        options.up = io::UpAxis::X;
        expectTurnedOutward(io::readMesh(real + "/scape/meshes/mesh" + pose + ".off", options),
                            std::string("SCAPE ") + pose);
    }
}

TEST(Orientation, AClosedSphereWoundInwardIsTurnedAndAnUprightSheetIsLeft) {
    io::Mesh box; // a closed octahedron wound inward, and a far upright square sheet
    box.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    box.triangles = {{0, 4, 2}, {2, 4, 1}, {1, 4, 3}, {3, 4, 0}, {0, 2, 5}, {2, 1, 5}, {1, 3, 5}, {3, 0, 5}}; // inward
    const std::uint32_t b = 6;
    box.positions.insert(box.positions.end(),
                         {{5, 5, 0}, {6, 5, 0}, {6, 5, 1}, {5, 5, 1}}); // upright: seen from both sides
    box.triangles.push_back({b, b + 1, b + 2}), box.triangles.push_back({b, b + 2, b + 3});
    const clean::OrientationReport r = clean::orientOutward(box);
    EXPECT_EQ(r.pieces, 2u);
    EXPECT_EQ(r.flippedPieces, 1u);
    EXPECT_EQ(r.undecidedPieces, 1u) << "a sheet seen from both sides has no inside";
    const io::Vec3f n = geometry::triangleNormal(box, box.triangles[0]);
    EXPECT_GT(n[0] + n[1] + n[2], 0) << "the octahedron's face on (1,0,0), (0,0,1), (0,1,0) faces out";
}

// Scanners look from the sides and above: a floor patch wound downward is turned up, even though
// a ray down from it meets nothing either.
TEST(Orientation, AFloorPatchWoundDownwardIsTurnedUp) {
    io::Mesh floor;
    floor.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    floor.triangles = {{0, 2, 1}, {0, 3, 2}}; // normals -z
    const clean::OrientationReport r = clean::orientOutward(floor);
    EXPECT_EQ(r.flippedPieces, 1u);
    EXPECT_GT(geometry::triangleNormal(floor, floor.triangles[0])[2], 0.99f);
}

} // namespace
} // namespace soma::test
