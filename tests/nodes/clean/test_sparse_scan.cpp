// clean.scan on sparse exports (nodes/clean/scan_cleaning.h): distances that depend on sampling
// follow the scan's own spacing, and no outlier or fragment step takes a limb.
#include "hw/scanner/scan_export.h"
#include "hw/subjects/body.h"
#include "geometry/mesh_geometry.h"
#include "nodes/clean/scan_cleaning.h"

#include <gtest/gtest.h>

namespace soma::test {
namespace {

double area(const io::Mesh& m) {
    double a = 0;
    for (const io::Triangle& t : m.triangles) a += geometry::triangleArea(m, t);
    return a;
}

// A 15 mm level set (edges 8-20 mm, like SCAPE's 1.5 cm) exported in 10 patches with gaps along
// their seams: with the old fixed 1 cm radius, SCAPE's patches lost 75% of their area.
const io::Mesh& sparseExport() {
    static const io::Mesh mesh = [] {
        const io::Mesh body =
            hw::makeBodySubject(hw::bodyPreset("female-average"), hw::posePreset("standard"), {0.015, 3}).mesh;
        hw::ExportDefects d;
        d.patches = 10, d.seamGaps = true;
        return hw::exportScan(body, d, 3).mesh;
    }();
    return mesh;
}

TEST(SparseScan, OutlierRadiusFollowsTheSpacingAndNoSkinIsLost) {
    clean::CleanOptions o;
    o.removeFloor = false;
    const clean::CleanResult r = clean::cleanScan(sparseExport(), o);
    EXPECT_GT(r.spacing, 0.008);
    EXPECT_LT(r.spacing, 0.02);
    double removed = 0;
    for (const clean::CleanStep& s : r.steps) removed += s.area;
    EXPECT_LT(removed, 0.001 * area(sparseExport())) << "m^2 removed of a skin without outliers";
    EXPECT_TRUE(r.warnings.empty());
    for (const clean::CleanStep& s : r.steps)
        if (s.step == "radius outliers") EXPECT_NE(s.note.find("x the median spacing"), std::string::npos) << s.note;
}

TEST(SparseScan, AStepThatWouldTakeMostOfACloudRemovesNothingAndWarns) {
    io::Mesh cloud;
    cloud.positions = sparseExport().positions; // a point cloud: no component exempts it
    clean::CleanOptions o;
    o.removeFloor = false, o.outlierRadius = 0.004; // set for a dense scan: every point is alone
    const clean::CleanResult r = clean::cleanScan(cloud, o);
    EXPECT_GE(r.mesh.vertexCount(), 0.97 * cloud.vertexCount()) << "the statistical test may take its few";
    for (const clean::CleanStep& s : r.steps)
        if (s.step == "radius outliers") EXPECT_EQ(s.vertices, 0u) << s.note;
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("radius outliers: would remove"), std::string::npos) << r.warnings[0];
    EXPECT_NE(r.warnings[0].find("nothing removed"), std::string::npos) << r.warnings[0];
}

} // namespace
} // namespace soma::test
