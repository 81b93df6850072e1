// Dark markers on a virtual scan: found within 2 mm of the truth landmarks, and named.
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "nodes/landmarks/landmark_sets.h"
#include "nodes/landmarks/marker_detection.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace soma;

namespace {

struct ScannedSubject {
    hw::Subject subject;
    hw::Scan scan;
};

const ScannedSubject& scanned() {
    static const ScannedSubject s = [] {
        ScannedSubject out{hw::makeBodySubject(hw::bodyPreset("female-average"), hw::posePreset("standard"), {0.006, 3}), {}};
        hw::ScannerParameters sp; // full resolution: 520 x 280 pixels, ~3 mm apart on the body
        out.scan = hw::scanSubject(out.subject, sp, 11);
        return out;
    }();
    return s;
}

double distance(const std::array<double, 3>& a, const openvdb::Vec3d& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

} // namespace

TEST(Markers, FoundWithinTwoMillimetresOfTheTruth) {
    const ScannedSubject& s = scanned();
    landmarks::MarkerDetection found = landmarks::detectMarkers(s.scan.mesh);
    std::vector<std::array<double, 3>> positions;
    for (const landmarks::Marker& m : found.markers) positions.push_back(m.position);
    std::vector<landmarks::NamedPosition> expected;
    for (const hw::Landmark& l : s.subject.landmarks) expected.push_back({l.name, {l.position[0], l.position[1], l.position[2]}});
    landmarks::Labelling named = landmarks::labelMarkers(positions, expected);
    double worst = 0, sum = 0;
    for (const landmarks::LabelledMarker& m : named.assigned) {
        double d = distance(positions[m.marker], s.subject.landmark(m.name)->position);
        worst = std::max(worst, d), sum += d;
        EXPECT_LT(d, 0.002) << m.name;
        EXPECT_GT(m.confidence, 0.5) << m.name;
    }
    std::printf("markers %zu, named %zu of %zu, missing:", found.markers.size(), named.assigned.size(), expected.size());
    for (const std::string& n : named.missing) std::printf(" %s", n.c_str());
    std::printf("; mean error %.2f mm, worst %.2f mm, noise rejects %zu\n", 1e3 * sum / std::max<std::size_t>(1, named.assigned.size()),
                1e3 * worst, found.rejectedSmall);
    // Markers in scanner holes (crotch, armpits) cannot be seen; every other one must be.
    EXPECT_GE(named.assigned.size(), expected.size() - 5);
    EXPECT_TRUE(named.unassigned.empty());
}

TEST(Markers, NoMarkersWhenThePenWasNotUsed) {
    const ScannedSubject& s = scanned();
    io::Mesh plain = s.scan.mesh;
    for (float& g : plain.gray) g = std::max(g, 0.3f); // paint every dot back to skin-ish tone
    EXPECT_TRUE(landmarks::detectMarkers(plain).markers.empty());
}

TEST(Markers, BadInputIsRefusedClearly) {
    io::Mesh cloud;
    cloud.positions = {{0, 0, 1}, {0, 0.01f, 1}, {0.01f, 0, 1}};
    EXPECT_THROW(landmarks::detectMarkers(cloud), std::invalid_argument); // no gray
    cloud.gray = {0.5f, 0.5f, 0.5f};
    EXPECT_THROW(landmarks::detectMarkers(cloud), std::invalid_argument); // no triangles
}

TEST(Labels, OffBodyMarkerStaysUnassignedAndMissingOneIsReported) {
    std::vector<landmarks::NamedPosition> expected = {{"navel", {0, 0.1, 1.0}}, {"vertex", {0, 0, 1.6}}};
    std::vector<std::array<double, 3>> markers = {{0.003, 0.1, 1.001}, {0.5, 0.5, 0.5}};
    landmarks::Labelling l = landmarks::labelMarkers(markers, expected);
    ASSERT_EQ(l.assigned.size(), 1u);
    EXPECT_EQ(l.assigned[0].name, "navel");
    EXPECT_GT(l.assigned[0].confidence, 0.9);
    EXPECT_EQ(l.missing, std::vector<std::string>{"vertex"});
    EXPECT_EQ(l.unassigned, std::vector<std::size_t>{1});
    // Two markers equally near one landmark: named, but with low confidence.
    l = landmarks::labelMarkers({{0.01, 0.1, 1.0}, {-0.01, 0.1, 1.0}}, {expected[0]});
    ASSERT_EQ(l.assigned.size(), 1u);
    EXPECT_LT(l.assigned[0].confidence, 0.05);
}
