// segment.body on other people's meshes (../shared/data/real/; skipped without them): SCAPE's
// one man in a stride and with his trunk turned, against his reference pose's labels carried by
// vertex index (the poses share one vertex order), and SHREC'07's clothed men in a T-pose.
#include "io/mesh_io.h"
#include "nodes/measure/trunk_profile.h"
#include "nodes/segment/body_segmentation.h"
#include "tests/io/io_test_util.h"

#include <gtest/gtest.h>

namespace soma::segment {
namespace {

io::Mesh readMetres(const std::string& path, io::UpAxis up) {
    io::ReadOptions options;
    options.units = io::LengthUnit::Metre;
    options.up = up;
    return io::readMesh(path, options);
}

io::Mesh scapePose(const std::string& real, const std::string& pose) {
    return readMetres(real + "/scape/meshes/" + pose + ".off", io::UpAxis::X);
}

// mesh035 stands in a stride (one foot 45 cm ahead) with its left arm raised forward: the line
// between the knees runs front to back, and until segment.body 47 the arms took each other's
// labels (agreement 0 on both). Its shoulders are turned 60 degrees from the pelvis besides, and
// across the pelvis the arms read 0.89 and 0.75 (segment.body 47-49). Across the shoulders
// (segment.body 50): arms 0.972 and 0.997, legs 0.952 and 0.901, head 0.951, trunk 0.987.
TEST(ScapeStride, ArmsAndLegsKeepTheirSidesWhenTheLegsStandFrontToBack) {
    REQUIRE_REAL_DATA(real);
    const BodySegmentation reference = segmentBody(scapePose(real, "mesh000"));
    ASSERT_TRUE(reference.reliable);
    const BodySegmentation stride = segmentBody(scapePose(real, "mesh035"));
    const std::vector<double> agree = labelAgreement(reference.labels, stride.labels);
    EXPECT_GT(agree[kArmLeft], 0.93);
    EXPECT_GT(agree[kArmRight], 0.93);
    EXPECT_GT(agree[kLegLeft], 0.85);
    EXPECT_GT(agree[kLegRight], 0.85);
    EXPECT_GT(agree[kHead], 0.9);
}

double apMax(const io::Mesh& pose, const BodySegmentation& body) {
    io::Mesh labelled = pose;
    labelled.labels = body.labels;
    const measure::TrunkProfile profile = measure::trunkProfile(labelled, body.frame, 0.005);
    return measure::trunkDescriptors(profile, body.frame.shoulder - body.frame.crotch).apMax;
}

// mesh026 stands with its shoulders turned 19 degrees from the line between its knees (one arm
// forward, the head turned). Across the knees, one deltoid went to the trunk, whose AP diameter
// read 0.414 m against the reference pose's 0.287, reliable (segment.body 49). Across the
// shoulders (segment.body 50): 0.308 m, labels 96.2% as the reference's by vertex (96.9% before).
TEST(ScapeTwist, AnArmRaisedForwardOnATurnedTrunkStaysOutOfTheTrunksDiameters) {
    REQUIRE_REAL_DATA(real);
    const io::Mesh mesh000 = scapePose(real, "mesh000"), mesh026 = scapePose(real, "mesh026");
    const BodySegmentation reference = segmentBody(mesh000), turned = segmentBody(mesh026);
    ASSERT_TRUE(reference.reliable);
    const std::vector<double> agree = labelAgreement(reference.labels, turned.labels);
    for (int p = kHead; p <= kLegRight; ++p) EXPECT_GT(agree[p], 0.9) << io::bodyPartName(p);
    EXPECT_NEAR(apMax(mesh026, turned), apMax(mesh000, reference), 0.1 * apMax(mesh000, reference));
}

// SHREC'07 humans 11 and 12 hold their arms out level in loose sleeves, whose web under the arm
// widens the sections by only 2-3 mm per step near the arm: until segment.body 47 the axilla
// stopped there, the trunk's half width read 0.34 m (19% of the stature) and the result was
// flagged. The half width is now the trunk's own below the web; the SMPL bodies' rule (arms
// beyond 0.105 of the stature) is the check, within 2 cm. Measured: 0.194 and 0.193 m.
TEST(Shrec07TPose, ArmsHeldOutInLooseSleevesArePartedBelowTheArmpitWeb) {
    REQUIRE_REAL_DATA(real);
    for (const char* id : {"11", "12"}) {
        const BodySegmentation body = segmentBody(readMetres(real + "/shrec07/meshes/" + id + ".off", io::UpAxis::Z));
        EXPECT_TRUE(body.reliable) << id << ": " << (body.issues.empty() ? "" : body.issues.front());
        EXPECT_NEAR(body.frame.lateralHalfWidth, 0.105 * body.frame.stature, 0.02) << id;
    }
}

} // namespace
} // namespace soma::segment
