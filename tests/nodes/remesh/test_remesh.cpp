// remesh.poisson and remesh.vdb: closed, manifold, self-intersection-free output with the
// `measured` flag, accuracy against the known truth, the shared interface, and bad input.
#include "tests/nodes/clean/synthetic_scan.h"
#include "tests/graph/run_command.h"
#include "geometry/constants.h"

#include "graph/registry.h"
#include "hw/phantoms.h"
#include "io/mesh_io.h"
#include "geometry/mesh_geometry.h"
#include "nodes/clean/scan_cleaning.h"
#include "nodes/register.h"
#include "nodes/remesh/cgal_tools.h"
#include "nodes/remesh/level_set_remesh.h"
#include "nodes/remesh/remesh_common.h"
#include "nodes/remesh/surface_quality.h"
#include "nodes/values/mesh_stats.h"
#include "nodes/values/table_value.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <chrono>
#include <filesystem>
#include <cmath>
#include <functional>
#include <iostream>

namespace soma::test {
namespace {

using remesh::SurfaceAccuracy;

ScanDefects holesAndNoiseOnly() {
    ScanDefects d;
    d.floor = d.layer = d.seams = d.cutSoles = false;
    d.outliers = d.fragments = 0;
    d.holes = 3;
    return d;
}

SurfaceAccuracy report(const std::string& what, const io::Mesh& result, const io::Mesh& truth, double seconds) {
    SurfaceAccuracy a = remesh::compareToTruth(result, truth);
    std::cout << what << " (" << seconds << " s):\n" << remesh::describeAccuracy(a);
    ::testing::Test::RecordProperty(what + "_measured_mean_mm", std::to_string(1e3 * a.measuredToTruth.mean));
    ::testing::Test::RecordProperty(what + "_volume_error_percent", std::to_string(a.volumeErrorPercent));
    return a;
}

void expectWatertight(const SurfaceAccuracy& a) {
    EXPECT_EQ(a.boundaryEdges, 0u);
    EXPECT_EQ(a.nonManifoldEdges, 0u);
    EXPECT_EQ(a.components, 1u);
    EXPECT_EQ(a.genus, 0);
}

template <typename Fn>
double timed(Fn&& fn) {
    auto t0 = std::chrono::steady_clock::now();
    fn();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(RemeshPoisson, SphereScanWithHolesIsClosedAndAccurate) {
    SyntheticScan s = makeScan(hw::sphere(0.15, 4), holesAndNoiseOnly());
    remesh::RemeshResult r;
    double t = timed([&] { r = remesh::remeshPoisson(s.scan, remesh::PoissonRemeshOptions{}); });
    SurfaceAccuracy a = report("poisson_sphere", r.mesh, s.truth, t);
    expectWatertight(a);
    EXPECT_LT(a.measuredToTruth.mean, 0.001);
    EXPECT_LT(std::abs(a.volumeErrorPercent), 0.5);
    EXPECT_GT(a.filledToTruth.count, 0u); // the holes are flagged as filled
    EXPECT_GT(r.measuredFraction, 0.8);
}

TEST(RemeshPoisson, FunctionIsTheSameOnOneThreadAndOnAll) {
    const io::Mesh shape = hw::ellipsoid(0.12, 0.08, 0.05, 4);
    const remesh::OrientedPoints input{shape.positions, geometry::vertexNormals(shape)};
    std::vector<io::Vec3f> samples;
    for (int i = 0; i < 4000; ++i)
        samples.push_back({0.15f * std::sin(0.37f * i), 0.1f * std::cos(0.11f * i), 0.06f * std::sin(0.05f * i)});
    std::vector<float> all, one;
    remesh::PoissonFunction(input, remesh::PoissonOptions{}).evaluate(samples, all);
    {
        tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
        remesh::PoissonFunction(input, remesh::PoissonOptions{}).evaluate(samples, one);
    }
    EXPECT_EQ(all, one); // the same bits: rows, sums and evaluation are split the same way
}

TEST(RemeshPoisson, LooserRefinementInsertsFewerVerticesAndKeepsTheSurface) {
    SyntheticScan s = makeScan(hw::sphere(0.15, 4), holesAndNoiseOnly());
    const remesh::OrientedPoints input{s.scan.positions, geometry::vertexNormals(s.scan)};
    remesh::PoissonOptions loose;
    loose.radiusEdgeRatio = 4;
    EXPECT_LT(remesh::PoissonFunction(input, loose).delaunayVertices(),
              remesh::PoissonFunction(input, remesh::PoissonOptions{}).delaunayVertices());
    remesh::PoissonRemeshOptions o;
    o.solver = loose;
    SurfaceAccuracy a = report("poisson_sphere_loose_refinement", remesh::remeshPoisson(s.scan, o).mesh, s.truth, 0);
    expectWatertight(a);
    EXPECT_LT(a.measuredToTruth.mean, 0.001);
    EXPECT_LT(std::abs(a.volumeErrorPercent), 0.5);
}

TEST(RemeshPoisson, GridThinningKeepsOnePointPerCellAndTheSurface) {
    SyntheticScan s = makeScan(hw::sphere(0.15, 4), holesAndNoiseOnly());
    remesh::OrientedPoints all{s.scan.positions, geometry::vertexNormals(s.scan)};
    const double spacing = 0.01;
    remesh::OrientedPoints thin = remesh::thinOnGrid(all, spacing);
    // A sphere of radius r crosses about 4 pi r^2 / spacing^2 x (3/2) cells of a cubic grid
    // (mean projected area of a cube cell is 3/2 of a face): the count of kept points.
    double cells = 4 * 3.141592653589793 * 0.15 * 0.15 / (spacing * spacing) * 1.5;
    EXPECT_LT(double(thin.points.size()), 1.2 * cells);
    EXPECT_GT(double(thin.points.size()), 0.5 * cells);
    EXPECT_LT(thin.points.size() * 3, all.points.size());

    remesh::PoissonRemeshOptions o;
    o.pointSpacing = spacing;
    remesh::RemeshResult r = remesh::remeshPoisson(s.scan, o);
    SurfaceAccuracy a = report("poisson_sphere_thinned", r.mesh, s.truth, 0);
    expectWatertight(a);
    EXPECT_LT(a.measuredToTruth.mean, 0.001);
    EXPECT_LT(std::abs(a.volumeErrorPercent), 0.5);
}

TEST(RemeshPoisson, CloseThinningKeepsOnePointOfEachNearCoincidentPair) {
    // A 20 x 20 lattice at 2 mm, every point doubled 0.3 mm off (a second head's layer): thinning
    // at 1 mm must keep exactly the lattice (the first of each pair, in order), all >= 1 mm apart.
    remesh::OrientedPoints pairs;
    for (int i = 0; i < 20; ++i)
        for (int j = 0; j < 20; ++j)
            for (float offset : {0.0f, 0.0003f}) {
                pairs.points.push_back({0.002f * i + offset, 0.002f * j, offset});
                pairs.normals.push_back({0, 0, 1});
            }
    const double distance = 0.001;
    remesh::OrientedPoints thin = remesh::thinCloserThan(pairs, distance);
    ASSERT_EQ(thin.points.size(), 400u);
    for (std::size_t i = 0; i < thin.points.size(); ++i) {
        EXPECT_EQ(thin.points[i], pairs.points[2 * i]); // the first of each pair, order kept
        for (std::size_t j = 0; j < i; ++j) {
            const io::Vec3f &a = thin.points[i], &b = thin.points[j];
            double d = std::sqrt(double(a[0] - b[0]) * (a[0] - b[0]) + double(a[1] - b[1]) * (a[1] - b[1]) +
                                 double(a[2] - b[2]) * (a[2] - b[2]));
            EXPECT_GE(d, distance) << i << " " << j;
        }
    }
    EXPECT_EQ(remesh::thinCloserThan(pairs, 0).points.size(), pairs.points.size()); // 0 keeps every point
}

TEST(RemeshVdb, SphereScanWithHolesIsClosedAndAccurate) {
    SyntheticScan s = makeScan(hw::sphere(0.15, 4), holesAndNoiseOnly());
    remesh::VdbRemeshOptions o;
    o.closing.closeBottom = false;
    remesh::RemeshResult r;
    double t = timed([&] { r = remesh::remeshVdb(s.scan, o); });
    SurfaceAccuracy a = report("vdb_sphere", r.mesh, s.truth, t);
    expectWatertight(a);
    EXPECT_LT(a.measuredToTruth.mean, 0.001);
    EXPECT_LT(std::abs(a.volumeErrorPercent), 0.5);
    EXPECT_GT(a.filledToTruth.count, 0u);
}

// CGAL's isotropic remeshing splits edges longer than 4/3 of the target and collapses those
// shorter than 4/5, so the edges end near the target; the surface must stay where it was.
TEST(RemeshVdb, IsotropicRemeshingGivesTargetEdgesAndKeepsTheSurface) {
    SyntheticScan s = makeScan(hw::sphere(0.15, 4), holesAndNoiseOnly());
    remesh::VdbRemeshOptions o;
    o.closing.closeBottom = false;
    const remesh::RemeshResult plain = remesh::remeshVdb(s.scan, o);
    o.finish.isotropicEdge = 0.012;
    const remesh::RemeshResult r = remesh::remeshVdb(s.scan, o);
    SurfaceAccuracy a = report("vdb_sphere_isotropic", r.mesh, s.truth, 0);
    expectWatertight(a);
    EXPECT_LT(a.measuredToTruth.mean, 0.001);
    EXPECT_LT(std::abs(a.volumeErrorPercent), 0.5);
    EXPECT_GT(a.filledToTruth.count, 0u) << "the flag is computed after remeshing";
    const double target = o.finish.isotropicEdge;
    double sum = 0, shortest = 1, longest = 0;
    std::size_t edges = 0, inRange = 0;
    for (const io::Triangle& t : r.mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            const io::Vec3f &p = r.mesh.positions[t[k]], &q = r.mesh.positions[t[(k + 1) % 3]];
            double len = std::sqrt(
                double((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2])));
            sum += len, ++edges, shortest = std::min(shortest, len), longest = std::max(longest, len);
            inRange += len >= 0.7 * target && len <= 1.4 * target;
        }
    const double mean = sum / double(edges), fraction = double(inRange) / double(edges);
    SurfaceAccuracy before = remesh::compareToTruth(plain.mesh, s.truth);
    std::cout << "isotropic 12 mm: mean edge " << mean * 1e3 << " mm (" << shortest * 1e3 << "-" << longest * 1e3
              << "), " << 100 * fraction << "% within 0.7-1.4 of the target; 5th-percentile smallest angle "
              << a.angleP5Deg << " deg (volumeToMesh " << before.angleP5Deg << ")\n";
    EXPECT_NEAR(mean, target, 0.2 * target);
    EXPECT_GT(fraction, 0.9); // 3 passes leave a few edges outside CGAL's [4/5, 4/3] band
    EXPECT_GT(a.angleP5Deg, before.angleP5Deg) << "more regular triangles than volumeToMesh's";
}

class RemeshBody : public ::testing::Test {
protected:
    void SetUp() override {
        body = makeHumanBody();
        if (body.positions.empty()) GTEST_SKIP() << "no " << sharedData() << "/makehuman/base.obj";
        ScanDefects d;
        d.holes = 3;
        d.holeRadius = 0.015;
        scan = makeScan(body, d);
        cleaned = clean::cleanScan(scan.scan, clean::CleanOptions{}).mesh;
    }
    io::Mesh body, cleaned;
    SyntheticScan scan;
};

TEST_F(RemeshBody, PoissonOnCleanedMakeHumanScan) {
    remesh::RemeshResult r;
    double t = timed([&] { r = remesh::remeshPoisson(cleaned, remesh::PoissonRemeshOptions{}); });
    for (const std::string& n : r.notes) std::cout << "  " << n << "\n";
    SurfaceAccuracy a = report("poisson_makehuman", r.mesh, scan.truth, t);
    EXPECT_EQ(a.boundaryEdges, 0u);
    EXPECT_EQ(a.nonManifoldEdges, 0u);
    EXPECT_EQ(a.components, 1u);
    // Not genus 0 yet: at a 4 mm voxel the nearly touching fingers join (docs/remesh.md).
    EXPECT_LE(a.genus, 12);
    EXPECT_LT(a.measuredToTruth.mean, 0.001);
    EXPECT_LT(std::abs(a.volumeErrorPercent), 0.5);
}

TEST_F(RemeshBody, VdbOnCleanedMakeHumanScan) {
    remesh::RemeshResult r;
    double t = timed([&] { r = remesh::remeshVdb(cleaned, remesh::VdbRemeshOptions{}); });
    SurfaceAccuracy a = report("vdb_makehuman", r.mesh, scan.truth, t);
    expectWatertight(a);
    EXPECT_LT(a.measuredToTruth.mean, 0.001);
    // Closing fills concavities narrower than hole_size (crotch, armpits, between fingers).
    EXPECT_LT(std::abs(a.volumeErrorPercent), 1.5);
}

/// A closed octahedron of circumradius r about c, wound outward.
void addOctahedron(io::Mesh& m, io::Vec3f c, float r) {
    const auto base = std::uint32_t(m.positions.size());
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {1.0f, -1.0f}) {
            io::Vec3f p = c;
            p[axis] += sign * r;
            m.positions.push_back(p);
        }
    // Vertices: 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z.
    const std::uint32_t faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                       {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (const auto& f : faces) m.triangles.push_back({base + f[0], base + f[1], base + f[2]});
}

TEST(RemeshFinish, PiecesUnderTwoVoxelsAcrossAreTrimmedLargerOnesKept) {
    io::Mesh surface;
    addOctahedron(surface, {0, 0, 0}, 0.05f);      // the body
    addOctahedron(surface, {0.2f, 0, 0}, 0.0005f); // 1 mm across: below a 4 mm voxel's resolution
    addOctahedron(surface, {0, 0.2f, 0}, 0.005f);  // 10 mm across: kept
    const io::Mesh scan = surface;                 // every piece is supported
    remesh::RemeshResult r = remesh::finishSurface(surface, scan, remesh::FinishOptions{}, 0.004);
    EXPECT_EQ(r.mesh.vertexCount(), 12u);
    EXPECT_EQ(r.droppedComponents, 1u);
    for (const io::Vec3f& p : r.mesh.positions) EXPECT_GT(std::abs(p[0] - 0.2f), 0.01f);
}

// Closing a scan with a speck beside it leaves a blob under two voxels across (as beside the
// soles of the peers' denser MakeHuman scan: nine 12-triangle blobs). A blob is not a sheet left
// by a hole wider than hole_size: remesh.vdb trims it, as finishSurface does, and keeps the body.
TEST(RemeshVdb, SubVoxelBlobsBesideTheBodyAreTrimmedNotTakenForAnOpenHole) {
    SyntheticScan s = makeScan(hw::sphere(0.15, 4), holesAndNoiseOnly());
    remesh::VdbRemeshOptions o;
    o.closing.closeBottom = false;
    addOctahedron(s.scan, {0.352f, 0, 0}, 0.002f); // 4 mm across, centred on a voxel
    const remesh::RemeshResult r = remesh::remeshVdb(s.scan, o);
    const SurfaceAccuracy a = remesh::compareToTruth(r.mesh, s.truth);
    expectWatertight(a);
    EXPECT_EQ(r.droppedComponents, 1u); // the speck's blob, trimmed by finishSurface
    EXPECT_LT(a.measuredToTruth.mean, 0.001);
}

double distanceFromOrigin(const io::Vec3f& p) {
    return std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
}

/// Largest | |p| - r | over the mesh's vertices, m.
double radialError(const io::Mesh& m, double r) {
    double worst = 0;
    for (const io::Vec3f& p : m.positions) worst = std::max(worst, std::abs(distanceFromOrigin(p) - r));
    return worst;
}

/// An implicit function evaluating `field` at each point.
remesh::ImplicitFunction implicitOf(std::function<double(const io::Vec3f&)> field) {
    return [field](const std::vector<io::Vec3f>& points, std::vector<float>& values) {
        values.resize(points.size());
        for (std::size_t i = 0; i < points.size(); ++i) values[i] = float(field(points[i]));
    };
}

TEST(RemeshContour, VerticesMoveOntoTheZeroOfASteepFunction) {
    // A smoothed step across a sphere (2 mm wide, like a Poisson indicator), sampled every 4 mm:
    // linear interpolation between samples misses its zero, two Newton steps find it.
    const double r = 0.05, width = 0.002, voxel = 0.004;
    const remesh::ImplicitFunction step =
        implicitOf([&](const io::Vec3f& p) { return std::tanh((distanceFromOrigin(p) - r) / width); });
    remesh::ContourOptions o;
    o.voxel = voxel;
    io::Mesh m = remesh::contourImplicit(step, {-0.06f, -0.06f, -0.06f}, {0.06f, 0.06f, 0.06f}, o);
    const double before = radialError(m, r);
    EXPECT_GT(before, 1e-4);
    EXPECT_TRUE(remesh::moveOntoZero(step, m, voxel, 2));
    EXPECT_LT(radialError(m, r), 1e-5);
    std::cout << "radial error " << before * 1e3 << " mm -> " << radialError(m, r) * 1e3 << " mm\n";
}

TEST(RemeshContour, AGapThinnerThanACoarseCellStillClosesTheSurface) {
    // A ball of radius 6 cm cut by a 6 mm slab between two coarse lattice planes (coarse cell
    // 16 mm, voxel 4 mm): every coarse sample around the slab is inside, so the band found on the
    // coarse lattice reaches into the slab only at the rim, and the slab's faces ran out of it.
    // The two halves came out open and were dropped: no surface at all (remesh.poisson 7).
    const double r = 0.06, gapLo = 0.005, gapHi = 0.011;
    const remesh::ImplicitFunction cut = implicitOf([&](const io::Vec3f& p) {
        const double slab = std::min(p[0] - gapLo, gapHi - p[0]); // > 0 inside the slab
        return std::max(distanceFromOrigin(p) - r, slab);
    });
    remesh::ContourOptions o;
    o.voxel = 0.004;
    io::Mesh m = remesh::contourImplicit(cut, {-0.07f, -0.07f, -0.07f}, {0.07f, 0.07f, 0.07f}, o);
    const nodes::MeshStats stats = nodes::computeMeshStats(m);
    EXPECT_EQ(stats.components, 2u);
    ASSERT_EQ(stats.boundaryEdges, 0u) << "an open edge";
    ASSERT_EQ(stats.nonManifoldEdges, 0u);
    // Enclosed volume against the ball less the slab, pi (r^2 x - x^3 / 3) between its planes:
    // within 3% (a 4 mm voxel rounds the slab's 6 mm and the ball's edge).
    const double volume = stats.volume;
    using soma::geometry::kPi;
    auto slice = [&](double x) { return kPi * (r * r * x - x * x * x / 3); };
    const double truth = 4 * kPi * r * r * r / 3 - (slice(gapHi) - slice(gapLo));
    std::cout << "volume " << std::abs(volume) * 1e6 << " cm^3 against " << truth * 1e6 << " cm^3\n";
    EXPECT_NEAR(std::abs(volume), truth, 0.03 * truth);
}

TEST(RemeshContour, MovesThatWouldMakeTheSurfaceCrossItselfAreUndone) {
    // A disc 1.6 mm thick and a function whose zero is its mid-plane: every vertex would land on
    // z = 0, the two faces on each other.
    io::Mesh disc = hw::ellipsoid(0.05, 0.05, 0.0008, 4);
    const remesh::ImplicitFunction plane = implicitOf([](const io::Vec3f& p) { return p[2]; });
    remesh::moveOntoZero(plane, disc, 0.004, 2);
    EXPECT_FALSE(remesh::selfIntersects(disc));
    float thickness = 0;
    for (const io::Vec3f& p : disc.positions) thickness = std::max(thickness, 2 * std::abs(p[2]));
    EXPECT_GT(thickness, 0.0015f);
}

TEST(RemeshAccuracy, AreaWeightedFiguresMatchAHandComputation) {
    const remesh::DistanceStats s = remesh::summarizeDistances({4, 1, 3, 2}, {5, 1, 1, 1});
    EXPECT_DOUBLE_EQ(s.mean, 2.5);      // (1 + 2 + 3 + 4) / 4
    EXPECT_DOUBLE_EQ(s.areaMean, 3.25); // (1 + 2 + 3 + 20) / 8
    EXPECT_DOUBLE_EQ(s.areaP95, 4.0);   // the cumulative weights 1, 2, 3, 8 reach 0.95 x 8 at 4
    EXPECT_DOUBLE_EQ(s.max, 4.0);
    EXPECT_DOUBLE_EQ(remesh::summarizeDistances({4, 1, 3, 2}).areaMean, 2.5); // no weights: all alike
}

/// A w x 1 m rectangle at height z, split into n x n squares of two triangles each, wound up.
void addRectangle(io::Mesh& m, float x0, float w, float z, int n) {
    const auto base = std::uint32_t(m.positions.size());
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.positions.push_back({x0 + w * float(i) / float(n), float(j) / float(n), z});
    auto at = [&](int i, int j) { return base + std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
}

// Half of a result 1 mm off the truth in 2 triangles, half 2 mm off in 800: by vertex the 2 mm
// half counts 200 times more; by area both count alike, whatever the tessellation.
TEST(RemeshAccuracy, AreaWeightedDistanceDoesNotDependOnTheTessellation) {
    io::Mesh truth, result;
    addRectangle(truth, 0, 2, 0, 1);
    addRectangle(result, 0, 1, 0.001f, 1);
    addRectangle(result, 1, 1, 0.002f, 20);
    const SurfaceAccuracy a = remesh::compareToTruth(result, truth);
    EXPECT_NEAR(a.resultToTruth.areaMean, 0.0015, 1e-7); // exact: half the area at each height
    EXPECT_GT(a.resultToTruth.mean, 0.00198);            // 441 vertices at 2 mm, 4 at 1 mm
    EXPECT_NEAR(a.resultToTruth.areaP95, 0.002, 1e-7);
}

TEST(RemeshInterface, BothTypesShareInterfaceAndPorts) {
    graph::Registries registries;
    nodes::registerAll(registries);
    const graph::NodeType* poisson = registries.nodes.find("remesh.poisson");
    const graph::NodeType* vdb = registries.nodes.find("remesh.vdb");
    ASSERT_TRUE(poisson && vdb);
    EXPECT_EQ(poisson->interface, "remesh");
    EXPECT_EQ(vdb->interface, "remesh");
    ASSERT_EQ(poisson->inputs.size(), vdb->inputs.size());
    ASSERT_EQ(poisson->outputs.size(), vdb->outputs.size());
    for (std::size_t i = 0; i < poisson->inputs.size(); ++i)
        EXPECT_TRUE(poisson->inputs[i].name == vdb->inputs[i].name && poisson->inputs[i].type == vdb->inputs[i].type);
    for (std::size_t i = 0; i < poisson->outputs.size(); ++i)
        EXPECT_TRUE(poisson->outputs[i].name == vdb->outputs[i].name &&
                    poisson->outputs[i].type == vdb->outputs[i].type);
}

TEST(RemeshBadInput, PointCloudWithoutNormalsGetsEstimatedOutwardNormals) {
    io::Mesh cloud = subdivide(hw::sphere(0.15, 3), 1);
    cloud.triangles.clear(); // points only, no normals
    remesh::RemeshResult r = remesh::remeshPoisson(cloud, remesh::PoissonRemeshOptions{});
    SurfaceAccuracy a = remesh::compareToTruth(r.mesh, hw::sphere(0.15, 5));
    expectWatertight(a);
    EXPECT_GT(a.volume, 0); // wound outward
    EXPECT_LT(std::abs(a.volumeErrorPercent), 1.0);
    bool estimated = false;
    for (const std::string& n : r.notes) estimated = estimated || n.find("estimated") != std::string::npos;
    EXPECT_TRUE(estimated);
}

TEST(RemeshBadInput, CoplanarPointsAreAClearError) {
    // A flat patch spans no volume: the Delaunay triangulation is 2D and there is no indicator function.
    remesh::OrientedPoints flat;
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j)
            flat.points.push_back({0.01f * i, 0.01f * j, 0.0f}), flat.normals.push_back({0, 0, 1});
    EXPECT_THROW(remesh::PoissonFunction(flat, remesh::PoissonOptions{}), remesh::RemeshError);
}

TEST(RemeshBadInput, AnOpenSheetEnclosesNoVolumeAndSaysSo) {
    // A wavy 1 m sheet (a floor left in a scan): Poisson has no inside to find.
    io::Mesh sheet;
    const std::uint32_t n = 60;
    for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t j = 0; j < n; ++j) {
            double x = double(i) / (n - 1), y = double(j) / (n - 1);
            sheet.positions.push_back({float(x), float(y), float(0.03 * std::sin(6 * x) * std::cos(5 * y))});
        }
    for (std::uint32_t i = 0; i + 1 < n; ++i)
        for (std::uint32_t j = 0; j + 1 < n; ++j) {
            std::uint32_t a = i * n + j;
            sheet.triangles.push_back({a, a + n, a + 1}), sheet.triangles.push_back({a + 1, a + n, a + n + 1});
        }
    remesh::PoissonRemeshOptions o;
    o.contour.voxel = 0.01;
    try {
        remesh::remeshPoisson(sheet, o);
        FAIL() << "an open sheet gave a surface";
    } catch (const remesh::RemeshError& e) {
        EXPECT_NE(std::string(e.what()).find("do not enclose a volume"), std::string::npos) << e.what();
    }
}

TEST(RemeshBadInput, EmptyScanIsAClearError) {
    EXPECT_THROW(remesh::remeshPoisson(io::Mesh{}, remesh::PoissonRemeshOptions{}), remesh::RemeshError);
    EXPECT_THROW(remesh::remeshVdb(io::Mesh{}, remesh::VdbRemeshOptions{}), remesh::RemeshError);
}

TEST(RemeshBadInput, ThousandTimesTooLargeFailsFastNamingUnits) {
    io::Mesh big = hw::sphere(150.0, 3); // a 30 cm ball in millimetres read as metres
    for (auto run : {0, 1}) {
        auto t0 = std::chrono::steady_clock::now();
        try {
            if (run == 0)
                remesh::remeshPoisson(big, remesh::PoissonRemeshOptions{});
            else
                remesh::remeshVdb(big, remesh::VdbRemeshOptions{});
            FAIL();
        } catch (const remesh::RemeshError& e) {
            EXPECT_NE(std::string(e.what()).find("units"), std::string::npos) << e.what();
        }
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
    }
}

/// A 30 x 20 x 30 cm block with a groove 5 cm wide and 15 cm deep down its top, through its
/// depth (like the gap between arm and trunk), contoured at 4 mm; and the same with a hole 6 cm
/// across in a side face, 10 cm from the groove, and an overlapping patch (10 x 10 cm, 1 mm
/// above the top, its rim 1 cm from the groove's edge: another head's view of the skin). With
/// `holeInGroove`, the hole is 4 cm across in the groove's wall instead (the unseen side of a
/// trunk facing the arm).
struct GroovedBlock {
    io::Mesh truth, scan;
    std::size_t holeTriangles = 0; ///< cut out of the truth
    void addPatch() {
        const auto base = std::uint32_t(scan.positions.size());
        const int n = 20; // 5 mm cells
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i)
                scan.positions.push_back({0.035f + 0.1f * float(i) / n, -0.05f + 0.1f * float(j) / n, 0.301f});
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const std::uint32_t v = base + std::uint32_t(j * (n + 1) + i);
                scan.triangles.push_back({v, v + 1, v + n + 2});
                scan.triangles.push_back({v, v + n + 2, v + n + 1});
            }
    }
    explicit GroovedBlock(bool holeInGroove = false) {
        const remesh::ImplicitFunction f = implicitOf([](const io::Vec3f& p) {
            const double box = std::max({std::abs(p[0]) - 0.15, std::abs(p[1]) - 0.1, std::abs(p[2] - 0.15) - 0.15});
            const double groove = std::max(std::abs(p[0]) - 0.025, 0.15 - p[2]);
            return std::max(box, -groove);
        });
        remesh::ContourOptions o;
        truth = remesh::contourImplicit(f, {-0.2f, -0.15f, -0.05f}, {0.2f, 0.15f, 0.35f}, o);
        std::vector<bool> keep(truth.triangleCount(), true);
        for (std::size_t t = 0; t < keep.size(); ++t) {
            const io::Vec3f c = io::triangleCentroid(truth, truth.triangles[t]);
            const float y = c[1], z = c[2] - (holeInGroove ? 0.22f : 0.1f), r = holeInGroove ? 0.02f : 0.03f;
            const bool inFace = holeInGroove ? std::abs(c[0] - 0.025f) < 0.002f : c[0] > 0.14f;
            keep[t] = !(inFace && y * y + z * z < r * r);
        }
        holeTriangles = std::size_t(std::count(keep.begin(), keep.end(), false));
        scan = geometry::compactMesh(truth, std::vector<bool>(truth.vertexCount(), true), keep, true);
        addPatch();
    }
};

/// remesh.vdb at its defaults on the block, timed and reported as `what`.
SurfaceAccuracy vdbOnBlock(const GroovedBlock& block, const std::string& what, remesh::RemeshResult& r) {
    double t = timed([&] { r = remesh::remeshVdb(block.scan, remesh::VdbRemeshOptions{}); });
    return report(what, r.mesh, block.truth, t);
}

// The closing at hole_size (9 cm) would fill the 5 cm groove too (its volume is 9% of the
// block's); remesh.vdb closes the hole in the side and leaves the groove open, and the patch's
// rim beside the groove, which lies on the top face, is no hole's.
TEST(RemeshVdb, ClosesTheHoleAndLeavesAGapNarrowerThanHoleSizeOpen) {
    const GroovedBlock block;
    ASSERT_GT(block.holeTriangles, 100u);
    remesh::RemeshResult r;
    SurfaceAccuracy a = vdbOnBlock(block, "vdb_grooved_block", r);
    expectWatertight(a);
    EXPECT_LT(std::abs(a.volumeErrorPercent), 1.0);
    EXPECT_LT(a.resultToTruth.mean, 0.001);
    EXPECT_GT(a.filledToTruth.count, 0u); // the hole is filled

    remesh::VdbRemeshOptions everywhere;
    everywhere.closing.seamSize = 0; // the closing at hole_size acts everywhere
    SurfaceAccuracy bridged =
        report("vdb_grooved_block_closed_everywhere", remesh::remeshVdb(block.scan, everywhere).mesh, block.truth, 0);
    EXPECT_GT(bridged.volumeErrorPercent, 5.0);
}

// A hole in the groove's wall borders the gap, and its opening is nearer its rim than the wall
// across: the closing's solid there is kept only under the wall's own surface continued (a
// plane), so the plug closes the hole flush and the groove stays open.
TEST(RemeshVdb, AHoleInAGapsWallIsClosedFlushAndTheGapStaysOpen) {
    const GroovedBlock block(true);
    ASSERT_GT(block.holeTriangles, 50u);
    remesh::RemeshResult r;
    SurfaceAccuracy a = vdbOnBlock(block, "vdb_grooved_block_hole_in_groove", r);
    expectWatertight(a);
    EXPECT_LT(std::abs(a.volumeErrorPercent), 0.2);
    // Across the hole (2 cm around its centre), the surface lies on the wall's plane x = 2.5 cm;
    // nothing lies in the groove (|x| < 2.5 cm) at the hole's height.
    std::size_t inHole = 0, inGroove = 0;
    double farthest = 0;
    for (const io::Vec3f& p : r.mesh.positions) {
        if (std::abs(p[1]) > 0.02f || std::abs(p[2] - 0.22f) > 0.02f) continue;
        if (std::abs(p[0]) < 0.02f) ++inGroove;
        if (std::abs(p[0] - 0.025f) < 0.01f) ++inHole, farthest = std::max(farthest, std::abs(p[0] - 0.025));
    }
    EXPECT_GT(inHole, 50u);
    EXPECT_EQ(inGroove, 0u);
    EXPECT_LT(farthest, 0.001) << "m from the wall's plane";
}

/// An empty folder `name` under the temp directory.
std::filesystem::path freshFolder(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// `soma run pipelines/PIPELINE ARGS` in `dir`, with its own cache there; stdout and stderr together.
test::CommandOutcome runPipeline(const std::filesystem::path& dir, const std::string& pipeline,
                                 const std::string& args) {
    return test::runCommand("cd '" + dir.string() + "' && '" SOMA_BINARY "' run '" SOMA_PIPELINES "/" + pipeline +
                            "' --cache cache --quiet " + args + " 2>&1");
}

// A virtual scan (ANSUR female, legs apart, seed 1027 of the validation cohort) whose plugs cut
// at the skin's continuation leave a crack the 1.2 cm seam does not bridge: sealed, the body came
// back hollow (9 pieces). The closing's whole plugs seal it at the same seam, with a warning, and
// the surface keeps the scan's skin (measured: skin to surface mean 0.90 mm, p95 2.1 mm; plugs
// cut at the skin and sealed at a 1.8 cm seam held as one piece but with its skin eroded away,
// p95 14.8 mm).
TEST(RemeshVdb, WherePlugsCutAtTheSkinLeakTheClosingsWholePlugsSealTheScan) {
    const std::filesystem::path dir = freshFolder("soma_remesh_vdb_leak");
    const test::CommandOutcome run = runPipeline(dir, "validate_subject.yaml",
                                                 "--set preset=ansur-female --set pose=legs-apart --set seed=1027 "
                                                 "--set remesh.type=remesh.vdb --target remesh.quality");
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_NE(run.output.find("sealed with the closing's whole solid near the rims"), std::string::npos) << run.output;
    const nodes::Table quality = nodes::readTableCsv(dir / "results/validate_subject/remesh.quality.csv");
    ASSERT_EQ(quality.rowCount(), 1u);
    EXPECT_LT(quality.numbers("skin_to_surface_mean")[0], 0.001); // m
    EXPECT_LT(quality.numbers("skin_to_surface_p95")[0], 0.003);
    std::filesystem::remove_all(dir);
}

// The default job's virtual scan (holes, noise, outliers) at the 1.2 cm seam: the seal leaks into
// the body through cracks, the skin's shell erodes to its middle and pockets open under it (45%
// of the surface fill, volume -7.9%, skin to surface p95 6.1 mm with remesh.vdb 7). The skin check
// counts that seal as leaked and the seam widens; the surface is the truth's within the issue's
// 2 mm (measured: 0.53 mm by area, volume +0.32%, one piece).
TEST(RemeshVdb, ASealThatLeavesTheSkinBehindCountsAsLeakedAndTheSeamWidens) {
    const std::filesystem::path dir = freshFolder("soma_remesh_vdb_skin");
    const test::CommandOutcome run = runPipeline(
        dir, "anthropometry.yaml", "--set remesh.type=remesh.vdb --target remesh.mesh remesh.quality scan.truth");
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_NE(run.output.find("held at a 0.018 m seam"), std::string::npos) << run.output;
    const std::filesystem::path results = dir / "results/anthropometry";
    const nodes::Table quality = nodes::readTableCsv(results / "remesh.quality.csv");
    ASSERT_EQ(quality.rowCount(), 1u);
    EXPECT_LT(quality.numbers("skin_to_surface_mean")[0], 0.001); // m
    EXPECT_LT(quality.numbers("skin_to_surface_p95")[0], 0.003);
    const remesh::SurfaceAccuracy a = remesh::compareToTruth(io::readMesh((results / "remesh.mesh.ply").string()),
                                                             io::readMesh((results / "scan.truth.ply").string()));
    EXPECT_LT(a.resultToTruth.areaMean, 0.002) << remesh::describeAccuracy(a);
    EXPECT_LT(std::abs(a.volumeErrorPercent), 1.0);
    EXPECT_EQ(a.components, 1u);
    std::filesystem::remove_all(dir);
}

TEST(RemeshBadInput, HoleWiderThanHoleSizeIsAClearError) {
    ScanDefects d = holesAndNoiseOnly();
    d.holes = 0;
    d.topCut = 0.06; // a 24 cm wide opening on a 30 cm ball
    SyntheticScan s = makeScan(hw::sphere(0.15, 4), d);
    remesh::VdbRemeshOptions o;
    o.closing.closeBottom = false;
    o.closing.holeSize = 0.03;
    try {
        remesh::remeshVdb(s.scan, o);
        FAIL();
    } catch (const remesh::RemeshError& e) {
        EXPECT_NE(std::string(e.what()).find("hole_size"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace soma::test
