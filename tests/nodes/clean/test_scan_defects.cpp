// The scanner's merge defects (bad triangles, non-manifold edges, duplicated vertices): the scan
// statistics see them, clean.scan's cleaning removes every one.
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "nodes/clean/scan_cleaning.h"

#include <gtest/gtest.h>

using namespace soma::hw;

namespace {

// A small scan of the default subject and posture, coarse so the ASan build stays quick.
ScannerParameters smallScanner() {
    ScannerParameters sp;
    sp.imageHeight = 150, sp.imageWidth = 81, sp.maxEdge = 0.03;
    return sp;
}

Subject& subject() {
    static Subject s = makeBodySubject(bodyPreset("female-obese"), posePreset("arms-relaxed"), {0.01, 3});
    return s;
}

/// Statistics after cleaning, and the vertices cleaning itself doubled: it splits a
/// non-manifold vertex into one copy per triangle fan, in place.
ScanStatistics cleanedStatistics(const Scan& scan, std::size_t& splitCopies) {
    soma::clean::CleanResult r = soma::clean::cleanScan(scan.mesh, soma::clean::CleanOptions{});
    splitCopies = 0;
    for (const soma::clean::CleanStep& step : r.steps)
        if (step.step == "non-manifold vertices") splitCopies = step.vertices;
    return scanStatistics(r.mesh);
}

} // namespace

TEST(ScanDefects, StatisticsCountTheDefectsAndCleaningRemovesThemAll) {
    ScannerParameters off = smallScanner();
    off.badTriangleFraction = off.nonManifoldFraction = off.duplicateVertexFraction = 0;
    Scan clean = scanSubject(subject(), off, 7);
    Scan flawed = scanSubject(subject(), smallScanner(), 7);
    ScanStatistics before = scanStatistics(clean.mesh), after = scanStatistics(flawed.mesh);
    std::printf("without defects: %zu triangles, %zu degenerate, %zu non-manifold edges, %zu duplicate vertices, %zu "
                "boundary edges\n",
                before.triangles, before.degenerateTriangles, before.nonManifoldEdges, before.duplicateVertices,
                before.boundaryEdges);
    std::printf("with the defaults: added %zu bad triangles, %zu fins, %zu doubled vertices; counted %zu degenerate, "
                "%zu non-manifold "
                "edges, %zu duplicate vertices, %zu boundary edges\n",
                flawed.badTriangles, flawed.nonManifoldEdges, flawed.duplicateVertices, after.degenerateTriangles,
                after.nonManifoldEdges, after.duplicateVertices, after.boundaryEdges);
    EXPECT_EQ(before.nonManifoldEdges, 0u) << "range images merged without defects are manifold";
    EXPECT_EQ(before.duplicateVertices, 0u);
    // The defect fractions of the triangle count, less what the draw could not place.
    EXPECT_GT(flawed.badTriangles, std::size_t(0.9 * 3e-4 * before.triangles));
    EXPECT_GT(flawed.nonManifoldEdges, std::size_t(0.5 * 2e-4 * before.triangles));
    EXPECT_EQ(after.nonManifoldEdges - before.nonManifoldEdges, flawed.nonManifoldEdges);
    EXPECT_EQ(after.duplicateVertices, flawed.duplicateVertices);
    // Each bad triangle is degenerate by the statistics' criteria; a doubled vertex may also
    // land on one of them, so allow a few more.
    EXPECT_GE(after.degenerateTriangles, before.degenerateTriangles + flawed.badTriangles);
    EXPECT_LE(after.degenerateTriangles, before.degenerateTriangles + flawed.badTriangles + 5);

    std::size_t splitCopies = 0;
    ScanStatistics cleaned = cleanedStatistics(flawed, splitCopies);
    std::printf("after clean.scan: %zu triangles, %zu degenerate, %zu non-manifold edges, %zu duplicate vertices (%zu "
                "copies from "
                "splitting non-manifold vertices)\n",
                cleaned.triangles, cleaned.degenerateTriangles, cleaned.nonManifoldEdges, cleaned.duplicateVertices,
                splitCopies);
    EXPECT_EQ(cleaned.nonManifoldEdges, 0u);
    EXPECT_EQ(cleaned.degenerateTriangles, 0u);
    EXPECT_EQ(cleaned.duplicateVertices, splitCopies) << "the scanner's doubled vertices are welded";
}

TEST(ScanDefects, SameSeedSameDefects) {
    ScannerParameters sp = smallScanner();
    sp.imageHeight = 100, sp.imageWidth = 54, sp.maxEdge = 0.05;
    sp.badTriangleFraction = sp.nonManifoldFraction = sp.duplicateVertexFraction = 3e-3;
    Scan a = scanSubject(subject(), sp, 11), b = scanSubject(subject(), sp, 11), c = scanSubject(subject(), sp, 12);
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
    EXPECT_EQ(a.mesh.positions, b.mesh.positions);
    EXPECT_GT(a.badTriangles + a.nonManifoldEdges + a.duplicateVertices, 10u);
    EXPECT_NE(a.mesh.triangles, c.mesh.triangles);
}
