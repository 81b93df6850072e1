// The remesh nodes' fidelity to the scan (nodes/remesh/fidelity.h): an export with holes and
// inward patches, cleaned, closes within a millimetre of its skin; the same export with its
// orientation step turned off grows balloons, and the remesh refuses them.
#include "hw/scanner/scan_export.h"
#include "hw/subjects/body.h"
#include "nodes/clean/scan_cleaning.h"
#include "nodes/remesh/remesh_common.h"
#include "nodes/remesh/surface_quality.h"

#include <gtest/gtest.h>

namespace soma::test {
namespace {

const io::Mesh& source() {
    static const io::Mesh mesh =
        hw::makeBodySubject(hw::bodyPreset("male-average"), hw::posePreset("standard"), {0.006, 3}).mesh;
    return mesh;
}

io::Mesh cleanedExport(int holes, bool orient, hw::ExportedScan* exported = nullptr, double flipped = 0.4,
                       std::uint64_t seed = 11) {
    hw::ExportDefects d;
    d.holes = holes, d.holeRadiusMin = 0.01, d.holeRadiusMax = 0.06, d.patches = 24, d.flippedShare = flipped;
    hw::ExportedScan e = hw::exportScan(source(), d, seed);
    clean::CleanOptions o;
    o.removeFloor = false, o.orient = orient;
    io::Mesh cleaned = clean::cleanScan(e.mesh, o).mesh;
    if (exported) *exported = std::move(e);
    return cleaned;
}

// Goals of the issue "Real scans in": within 1 mm mean and 3 mm p95 of the skin both ways, and
// no output farther from the input than the largest hole it bridged.
TEST(RemeshFidelity, AnExportWithHolesAndInwardPatchesClosesWithinAMillimetreOfItsSkin) {
    hw::ExportedScan exported;
    const io::Mesh scan = cleanedExport(10, true, &exported);
    const remesh::RemeshResult r = remesh::remeshPoisson(scan, remesh::PoissonRemeshOptions{});
    const remesh::RemeshQuality& q = r.quality;
    EXPECT_LT(q.skinToSurface.areaMean, 0.001);
    EXPECT_LT(q.skinToSurface.areaP95, 0.003);
    EXPECT_LT(q.surfaceToSkin.areaMean, 0.001);
    EXPECT_LT(q.surfaceToSkin.areaP95, 0.003);
    EXPECT_GE(q.holes, 10u);
    EXPECT_NEAR(q.largestHoleDiameter, 2 * exported.largestHoleRadius, 0.35 * 2 * exported.largestHoleRadius)
        << "a cut hole's rim is the hole";
    EXPECT_LE(q.maxFillDistance, q.largestHoleDiameter);
    EXPECT_GT(q.fillArea, 0.0);
    const remesh::SurfaceAccuracy truth = remesh::compareToTruth(r.mesh, source());
    EXPECT_LT(std::abs(truth.volumeErrorPercent), 1.0) << "holes up to 12 cm across, filled";
}

// Measured: with 5, 10 and 20% of 24 patches inward (three seeds each) all nine remeshes grew
// balloons 65-253 mm off the scan, and all nine failed; with 40% the Poisson surface can miss the
// scan altogether, which fails too (remesh_common.h).
TEST(RemeshFidelity, BalloonsFromInwardPatchesFailTheRemeshSayingWhere) {
    const io::Mesh scan = cleanedExport(0, false, nullptr, 0.1, 1);
    try {
        remesh::remeshPoisson(scan, remesh::PoissonRemeshOptions{});
        FAIL() << "a remesh of inward patches passed";
    } catch (const remesh::RemeshError& e) {
        const std::string m = e.what();
        SCOPED_TRACE(m);
        EXPECT_NE(m.find("beyond the reach of any hole of the scan"), std::string::npos) << m;
        EXPECT_NE(m.find("the scan has no hole"), std::string::npos) << m;
        EXPECT_NE(m.find("orientation step"), std::string::npos) << m;
    }
}

TEST(RemeshFidelity, AClosedScanHasNoHoleAndNoFillBeyondTheContouringsSlack) {
    const remesh::RemeshResult r = remesh::remeshPoisson(source(), remesh::PoissonRemeshOptions{});
    EXPECT_EQ(r.quality.holes, 0u);
    EXPECT_EQ(r.quality.largestHoleDiameter, 0.0);
    EXPECT_LE(r.quality.maxFillDistance, remesh::FidelityOptions{}.slack);
    EXPECT_EQ(r.quality.skinToSurface.count, source().vertexCount());
}

} // namespace
} // namespace soma::test
