// The virtual scanner: determinism, scan statistics, holes where occlusion makes them, noise
// bound, outliers, markers, floor.
#include "hw/device.h"
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "geometry/mesh_geometry.h"
#include "geometry/vec3.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace soma::hw;

namespace {

// A reduced default scan: the default heads and noise, fewer pixels and a coarser subject,
// so the suite stays fast in the ASan build. docs/acquisition.md gives the full-size figures.
ScannerParameters testScanner() {
    ScannerParameters sp;
    sp.imageHeight = 300, sp.imageWidth = 162;
    sp.maxEdge = 0.02;
    return sp;
}

struct Fixture {
    Subject subject = makeBodySubject(bodyPreset("female-obese"), posePreset("arms-relaxed"), {0.006, 3});
    Scan scan = scanSubject(subject, testScanner(), 7);
};

const Fixture& fixture() {
    static Fixture f;
    return f;
}

openvdb::Vec3d at(const soma::io::Mesh& m, std::size_t i) { return soma::geometry::toVec3d(m.positions[i]); }

} // namespace

TEST(VirtualScanner, SameSeedSameScanOtherSeedOtherNoise) {
    Subject s = makeBodySubject(bodyPreset("male-average"), posePreset("standard"), {0.01, 3});
    ScannerParameters sp;
    sp.imageHeight = 120, sp.imageWidth = 64, sp.maxEdge = 0.05;
    Scan a = scanSubject(s, sp, 42), b = scanSubject(s, sp, 42), c = scanSubject(s, sp, 43);
    EXPECT_EQ(a.mesh.positions, b.mesh.positions);
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
    EXPECT_EQ(a.mesh.gray, b.mesh.gray);
    EXPECT_NE(a.mesh.positions, c.mesh.positions);
}

TEST(VirtualScanner, ScanStatisticsOfTheReducedDefaultScan) {
    const Fixture& f = fixture();
    ScanStatistics st = scanStatistics(f.scan.mesh);
    soma::io::Mesh body; // the floor points would "cover" the soles
    for (std::size_t i = 0; i < f.scan.mesh.vertexCount(); ++i)
        if (f.scan.mesh.scalars.at("floor")[i] == 0) body.positions.push_back(f.scan.mesh.positions[i]);
    std::vector<bool> covered = coveredVertices(f.subject.mesh, body, 0.008);
    std::vector<double> area = soma::geometry::vertexAreas(f.subject.mesh);
    double total = 0, holes = 0, soles = 0, solesArea = 0;
    for (std::size_t v = 0; v < area.size(); ++v) {
        total += area[v];
        if (!covered[v]) holes += area[v];
        if (f.subject.mesh.positions[v][2] < 0.004 && f.subject.mesh.normals[v][2] < -0.8)
            solesArea += area[v], soles += covered[v] ? 0 : area[v];
    }
    auto uncoveredNear = [&](const char* name, double radius) {
        openvdb::Vec3d c = f.subject.landmark(name)->position;
        double a = 0, h = 0;
        for (std::size_t v = 0; v < area.size(); ++v)
            if ((at(f.subject.mesh, v) - c).length() < radius) a += area[v], h += covered[v] ? 0 : area[v];
        return h / a;
    };
    double holeFraction = holes / total;
    std::printf(
        "scan: %zu points, %zu triangles, %zu boundary loops, %zu boundary edges, %zu outliers, %zu floor points\n",
        st.points, st.triangles, st.boundaryLoops, st.boundaryEdges, f.scan.outliers, f.scan.floorPoints);
    std::printf("holes: %.1f%% of the source area; uncovered near axilla_l %.0f%%, crotch %.0f%%, vertex %.0f%%, soles "
                "%.0f%%\n",
                100 * holeFraction, 100 * uncoveredNear("axilla_l", 0.04), 100 * uncoveredNear("crotch", 0.04),
                100 * uncoveredNear("vertex", 0.04), 100 * soles / solesArea);
    EXPECT_GT(st.points, 50000u);
    EXPECT_GT(st.boundaryLoops, 20u) << "a real scan is full of holes";
    EXPECT_GT(holeFraction, 0.03);
    EXPECT_LT(holeFraction, 0.35);
    EXPECT_GT(soles / solesArea, 0.9) << "nobody scans the soles";
    EXPECT_GT(uncoveredNear("axilla_l", 0.04), 2 * holeFraction) << "armpits are occluded";
    EXPECT_GT(uncoveredNear("crotch", 0.04), 2 * holeFraction) << "the crotch is occluded";
    EXPECT_GT(uncoveredNear("vertex", 0.04), holeFraction) << "the top of the head is grazing";
}

TEST(VirtualScanner, EveryPointIsWithinThreeNoiseSdOfTheSourceExceptOutliers) {
    const Fixture& f = fixture();
    const soma::io::Mesh& m = f.scan.mesh;
    MeshDistance distance(f.subject.mesh, 0.03);
    const std::vector<float>& sd = m.scalars.at("noise_sd");
    const std::vector<float>& outlier = m.scalars.at("outlier");
    const std::vector<float>& floor = m.scalars.at("floor");
    std::size_t checked = 0, beyond = 0, outliers = 0, outliersOff = 0;
    double worst = 0;
    // The rays hit the trilinear level set; the truth mesh is its marching-cubes facets, which
    // cut creases and tight curves by up to a few tenths of a voxel.
    const double surfaceTolerance = 0.2 * 0.006;
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        if (floor[i] > 0) continue;
        double bound = 3 * sd[i] + f.scan.heads.at(m.labels[i]).registrationBound + surfaceTolerance;
        double d = distance(at(m, i));
        if (d > bound && outlier[i] == 0) worst = std::max(worst, d - bound);
        if (outlier[i] > 0) {
            ++outliers, outliersOff += d > bound;
            continue;
        }
        ++checked, beyond += d > bound;
    }
    std::printf("%zu points checked, %zu beyond 3 SD (worst by %.2f mm); %zu outliers, %zu of them off the surface\n",
                checked, beyond, worst * 1e3, outliers, outliersOff);
    EXPECT_EQ(beyond, 0u);
    EXPECT_GT(outliers, 5u);
    EXPECT_GE(outliersOff, outliers * 9 / 10) << "outliers are thrown 2-15 cm along the ray";
    for (float s : sd) EXPECT_TRUE(s >= 0.2e-3f - 1e-9f && s <= 1.4e-3f + 1e-9f);
}

TEST(VirtualScanner, MarkersAreDarkerThanSkin) {
    const Fixture& f = fixture();
    const soma::io::Mesh& m = f.scan.mesh;
    double skin = 0, marker = 0;
    std::size_t nSkin = 0, nMarker = 0;
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        if (m.scalars.at("floor")[i] > 0 || m.scalars.at("outlier")[i] > 0) continue;
        double nearest = 1;
        for (const Landmark& l : f.subject.landmarks) nearest = std::min(nearest, (at(m, i) - l.position).length());
        if (nearest < 0.003)
            marker += m.gray[i], ++nMarker;
        else if (nearest > 0.02)
            skin += m.gray[i], ++nSkin;
    }
    ASSERT_GT(nMarker, 10u);
    EXPECT_LT(marker / nMarker, 0.5 * skin / nSkin);
}

TEST(VirtualScanner, FloorPatchAroundTheFeet) {
    const Fixture& f = fixture();
    EXPECT_GT(f.scan.floorPoints, 1000u);
    for (std::size_t i = 0; i < f.scan.mesh.vertexCount(); ++i)
        if (f.scan.mesh.scalars.at("floor")[i] > 0 && f.scan.mesh.scalars.at("outlier")[i] == 0)
            ASSERT_LT(std::abs(f.scan.mesh.positions[i][2]), 0.006);
}

TEST(Devices, VirtualScannerDeviceGivesTruthBesideTheScan) {
    ScannerParameters sp;
    sp.imageHeight = 80, sp.imageWidth = 44, sp.maxEdge = 0.06;
    VirtualScannerDevice device(makeBodySubject(bodyPreset("male-athletic"), posePreset("legs-apart"), {0.012, 3}), sp,
                                1);
    Acquisition a = device.acquire();
    EXPECT_GT(a.scan.vertexCount(), 1000u);
    ASSERT_TRUE(a.truth.has_value());
    EXPECT_FALSE(a.truth->landmarks.empty());
    EXPECT_NE(device.name().find("8 heads"), std::string::npos);
}

TEST(Devices, FileDeviceReadsWithUnits) {
    std::string path = ::testing::TempDir() + "/hw_file_device.ply";
    soma::io::Mesh m;
    m.positions = {{0, 0, 0}, {1000, 0, 0}, {0, 0, 1700}};
    m.triangles = {{0, 1, 2}};
    soma::io::writeMesh(path, m);
    soma::io::ReadOptions options;
    options.units = soma::io::LengthUnit::Millimetre;
    FileDevice device(path, options);
    Acquisition a = device.acquire();
    EXPECT_FLOAT_EQ(a.scan.positions[2][2], 1.7f);
    EXPECT_FALSE(a.truth.has_value());
}
