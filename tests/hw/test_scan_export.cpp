// The scanner software's export mode: a closed body decimated to the vertex count of a typical
// export keeps its surface (the goal: within 1 mm mean of the source).
#include "geometry/mesh_topology.h"
#include "geometry/surface_distance.h"
#include "hw/scanner/scan_export.h"
#include "hw/subjects/body.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

using namespace soma;

TEST(ScanExport, ExportModeDecimatesToTheVertexCountWithinAMillimetreOfTheSource) {
    const hw::Subject s = hw::makeBodySubject(hw::bodyPreset("male-average"), hw::posePreset("standard"), {0.005});
    ASSERT_GT(s.mesh.vertexCount(), 60000u);
    hw::ExportDefects d;
    d.vertices = 20000;
    const io::Mesh out = hw::exportScan(s.mesh, d, 3).mesh;
    EXPECT_LE(out.vertexCount(), 20000u);
    EXPECT_GE(out.vertexCount(), 19000u);
    // Still closed: decimation opens no hole and joins no third triangle to an edge.
    const geometry::OpenEdges open = geometry::countOpenEdges(geometry::countEdgeUses(out.triangles));
    EXPECT_EQ(open.boundary, 0u);
    EXPECT_EQ(open.nonManifold, 0u);
    // The source's vertices against the export's surface (many candidates: its triangles are
    // about three times the source's).
    std::vector<double> d2 = geometry::SurfaceDistance(out, 64).distances(s.mesh.positions);
    const double mean = std::accumulate(d2.begin(), d2.end(), 0.0) / double(d2.size());
    std::sort(d2.begin(), d2.end());
    EXPECT_LT(mean, 0.001);
    EXPECT_LT(d2[d2.size() * 95 / 100], 0.002);
    std::printf("export mode: %zu -> %zu vertices, source to export mean %.3f mm, p95 %.3f mm, max %.3f mm\n",
                s.mesh.vertexCount(), out.vertexCount(), mean * 1e3, d2[d2.size() * 95 / 100] * 1e3, d2.back() * 1e3);
}
