// Dark markers on a virtual scan: found within 2 mm of the truth landmarks, and named.
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "nodes/landmarks/landmark_sets.h"
#include "nodes/landmarks/marker_detection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace soma;

namespace {

struct ScannedSubject {
    hw::Subject subject;
    hw::Scan scan;
};

const ScannedSubject& scanned() {
    static const ScannedSubject s = [] {
        ScannedSubject out{
            hw::makeBodySubject(hw::bodyPreset("female-average"), hw::posePreset("standard"), {0.006, 3}), {}};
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
    for (const hw::Landmark& l : s.subject.landmarks)
        expected.push_back({l.name, {l.position[0], l.position[1], l.position[2]}});
    landmarks::Labelling named = landmarks::labelMarkers(positions, expected);
    double worst = 0, sum = 0;
    for (const landmarks::LabelledMarker& m : named.assigned) {
        double d = distance(positions[m.marker], s.subject.landmark(m.name)->position);
        worst = std::max(worst, d), sum += d;
        // The fingertips face the floor, where no head looks: only the finger's sides around the
        // dot are seen, so its centre comes out 3-4 mm above and in front of the tip.
        EXPECT_LT(d, m.name.rfind("dactylion", 0) == 0 ? 0.005 : 0.002) << m.name;
        EXPECT_GT(m.confidence, 0.5) << m.name;
    }
    std::printf("markers %zu, named %zu of %zu, missing:", found.markers.size(), named.assigned.size(),
                expected.size());
    for (const std::string& n : named.missing) std::printf(" %s", n.c_str());
    std::printf("; mean error %.2f mm, worst %.2f mm, noise rejects %zu\n",
                1e3 * sum / std::max<std::size_t>(1, named.assigned.size()), 1e3 * worst, found.rejectedSmall);
    // Markers in scanner holes (crotch, armpits) cannot be seen; every other one must be.
    EXPECT_GE(named.assigned.size(), expected.size() - 5);
    EXPECT_TRUE(named.unassigned.empty());
}

TEST(Markers, PelvicExtremityAndFaceLandmarksAreNamedOnAScan) {
    // The built-in body's glabella, iliospinalia, iliocristalia, pternia and akropodia: painted by
    // the scanner, found and named by the nearest expected position (the suite's one scan, so the
    // test adds no scanning time under ASan).
    const hw::Subject& subject = scanned().subject;
    const hw::Scan& scan = scanned().scan;
    std::vector<std::array<double, 3>> positions;
    for (const landmarks::Marker& m : landmarks::detectMarkers(scan.mesh).markers) positions.push_back(m.position);
    std::vector<landmarks::NamedPosition> expected, found;
    for (const hw::Landmark& l : subject.landmarks)
        expected.push_back({l.name, {l.position[0], l.position[1], l.position[2]}});
    landmarks::Labelling named = landmarks::labelMarkers(positions, expected);
    for (const landmarks::LabelledMarker& m : named.assigned) found.push_back({m.name, positions[m.marker]});
    for (const char* name : {"glabella", "iliospinale_l", "iliospinale_r", "iliocristale_l", "iliocristale_r",
                             "pternion_l", "pternion_r", "akropodion_l", "akropodion_r"}) {
        auto it = std::find_if(named.assigned.begin(), named.assigned.end(),
                               [&](const landmarks::LabelledMarker& m) { return m.name == name; });
        if (it == named.assigned.end()) {
            ADD_FAILURE() << name << " not named";
            continue;
        }
        double d = distance(positions[it->marker], subject.landmark(name)->position);
        EXPECT_LT(d, 0.003) << name;
        EXPECT_GT(it->confidence, 0.5) << name;
        std::printf("%-15s marker %.2f mm from the truth, confidence %.2f\n", name, 1e3 * d, it->confidence);
    }
    // The fingertip dots face the floor and are often unseen (always at coarser resolutions); the
    // dactylia then come from the labelled body: the arm's farthest point from the named wrist.
    std::vector<landmarks::NamedPosition> tips =
        landmarks::dactylionStandIns({"dactylion_l", "dactylion_r"}, subject.mesh, found);
    ASSERT_EQ(tips.size(), 2u);
    for (const landmarks::NamedPosition& t : tips) {
        double d = distance(t.position, subject.landmark(t.name)->position);
        EXPECT_LT(d, 0.004) << t.name << ": the 6 mm mesh rounds the fingertip off (3.4 mm measured)";
        std::printf("%-15s from the labelled body %.2f mm from the truth\n", t.name.c_str(), 1e3 * d);
    }
}

TEST(Markers, NoMarkersWhenThePenWasNotUsed) {
    const ScannedSubject& s = scanned();
    io::Mesh plain = s.scan.mesh;
    for (float& g : plain.gray)
        g = std::max(g, 0.5f); // skin-ish: a 0.3 dot on fully lit skin (0.62) is still below half the tone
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
