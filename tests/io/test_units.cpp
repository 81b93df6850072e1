// Units, up axis and the body-extent check.

#include "tests/io/io_test_util.h"

namespace soma::io::test {
namespace {

TEST(Units, CoordinatesAreConvertedToMetres) {
    ReadOptions options;
    options.units = LengthUnit::Millimetre;
    const Mesh m = readMesh(writeFile("mm.xyz", "1712 0 -500\n"), options);
    EXPECT_FLOAT_EQ(m.positions[0][0], 1.712f);
    EXPECT_FLOAT_EQ(m.positions[0][2], -0.5f);
    EXPECT_DOUBLE_EQ(metresPer(parseLengthUnit("cm")), 0.01);
    EXPECT_DOUBLE_EQ(metresPer(parseLengthUnit("dm")), 0.1);
    EXPECT_THROW(parseLengthUnit("inch"), MeshIoError);
    EXPECT_STREQ(lengthUnitName(LengthUnit::Decimetre), "dm");
}

TEST(UpAxis, YUpFileIsRotatedToZUpKeepingHandedness) {
    ReadOptions options;
    options.up = UpAxis::Y;
    options.units = LengthUnit::Centimetre;
    const Mesh m = readMesh(writeFile("yup.xyz", "100 200 300 0 1 0\n0 0 0 0 0 1\n"), options);
    EXPECT_FLOAT_EQ(m.positions[0][0], 1.0f);
    EXPECT_FLOAT_EQ(m.positions[0][1], -3.0f);
    EXPECT_FLOAT_EQ(m.positions[0][2], 2.0f);
    EXPECT_EQ(m.normals[0], (Vec3f{0, 0, 1})) << "the file's up becomes +z";
    EXPECT_EQ(m.normals[1], (Vec3f{0, -1, 0})) << "normals rotate, they are not scaled";
    EXPECT_EQ(parseUpAxis("y"), UpAxis::Y);
    EXPECT_THROW(parseUpAxis("q"), MeshIoError);
}

Mesh segment(float length) {
    Mesh m;
    m.positions = {{0, 0, 0}, {0, 0, length}};
    return m;
}

TEST(BodyExtent, PlausibleBodyPasses) {
    EXPECT_NO_THROW(checkBodyExtent(segment(1.7f), LengthUnit::Metre, "body.ply"));
}

TEST(BodyExtent, ImplausibleExtentSaysWhichUnitsWouldFit) {
    try {
        checkBodyExtent(segment(1712.0f), LengthUnit::Metre, "body.ply");
        FAIL() << "no error";
    } catch (const MeshIoError& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind("body.ply: extent 1712 m with units m", 0), 0u) << message;
        EXPECT_NE(message.find("with units mm it would be 1.712 m"), std::string::npos) << message;
    }
    try {
        checkBodyExtent(segment(0.001712f), LengthUnit::Millimetre, "small.obj"); // 1.712 read as mm
        FAIL() << "no error";
    } catch (const MeshIoError& e) {
        EXPECT_NE(std::string(e.what()).find("with units m it would be 1.712 m"), std::string::npos) << e.what();
    }
}

TEST(BodyExtent, HopelessExtentSaysNoUnitsFit) {
    try {
        checkBodyExtent(segment(1e6f), LengthUnit::Millimetre, "huge.stl");
        FAIL() << "no error";
    } catch (const MeshIoError& e) {
        EXPECT_NE(std::string(e.what()).find("no declared units would make it fit"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace soma::io::test
