// Units and up axis guessed from the body (io/body_frame.h): other people's bodies in every
// axis and unit. Truth: SCAPE is written x up in metres (its README); MakeHuman's base.obj is y up
// in decimetres and SMPL's man y up in metres (test_shared_data.cpp checks both).

#include "io/body_frame.h"
#include "tests/io/io_test_util.h"

#include <spdlog/fmt/fmt.h>

#include <algorithm>

namespace soma::io::test {
namespace {

constexpr UpAxis kAxes[] = {UpAxis::X, UpAxis::Y, UpAxis::Z, UpAxis::NegX, UpAxis::NegY, UpAxis::NegZ};
constexpr LengthUnit kUnits[] = {LengthUnit::Millimetre, LengthUnit::Centimetre, LengthUnit::Decimetre,
                                 LengthUnit::Metre};

/// `body` (metres, z up) as a file in `units` with `up`, read back with both guessed.
void expectGuessedInEveryFrame(const Mesh& body, const std::string& name) {
    for (UpAxis up : kAxes)
        for (LengthUnit units : kUnits) {
            Mesh file = body;
            for (Vec3f& p : file.positions) {
                p = turnZToUp(p, up);
                for (float& c : p) c = static_cast<float>(c / metresPer(units));
            }
            file.normals.clear();
            const std::string path = scratchPath(name + ".ply");
            writeMesh(path, file);
            ReadOptions options;
            options.up = UpAxis::Auto, options.units = LengthUnit::Auto;
            FileFrame frame;
            const Mesh back = readMesh(path, options, &frame);
            const std::string where = fmt::format("{} written {} up in {}: {}; {}", name, upAxisName(up),
                                                  lengthUnitName(units), frame.upReason, frame.unitsReason);
            EXPECT_EQ(frame.up, up) << where;
            EXPECT_EQ(frame.units, units) << where;
            float worst = 0;
            for (std::size_t i = 0; i < body.positions.size(); ++i)
                for (int a = 0; a < 3; ++a)
                    worst = std::max(worst, std::abs(back.positions[i][a] - body.positions[i][a]));
            EXPECT_LT(worst, 2e-6f) << where << ": the reader's rotation does not undo the frame";
        }
}

Mesh readShared(const std::string& relative, LengthUnit units, std::vector<std::string> groups = {}) {
    ReadOptions options;
    options.units = units, options.up = UpAxis::Y, options.objGroups = std::move(groups);
    return readMesh(std::string(SOMA_SHARED_DATA) + "/" + relative, options);
}

TEST(BodyFrame, MakeHumanAndSmplAreGuessedInEveryAxisAndUnit) {
    if (!std::filesystem::exists(std::string(SOMA_SHARED_DATA) + "/makehuman/base.obj"))
        GTEST_SKIP() << "shared data absent: " << SOMA_SHARED_DATA;
    expectGuessedInEveryFrame(readShared("makehuman/base.obj", LengthUnit::Decimetre, {"body"}), "makehuman");
    expectGuessedInEveryFrame(readShared("smpl/human_man.obj", LengthUnit::Metre), "smpl_man");
    expectGuessedInEveryFrame(readShared("smpl/human_woman.obj", LengthUnit::Metre), "smpl_woman");
}

// SCAPE's 74 poses, written x up in metres, include crouching, kneeling, one-legged and arms-up
// poses. The axis must be right on every one, the sign on at least 90% (measured: 68 of 74; five
// of the six wrong are 1.41-1.58 m tall, bent or crouched, their lowest slab a toe (5 x 3 cm on
// mesh006), one flagged thin; mesh018, 1.87 m, arms up on tiptoe, has hands wider than its toes).
TEST(BodyFrame, ScapePosesAreXUpInMetres) {
    REQUIRE_REAL_DATA(real);
    int poses = 0, signRight = 0;
    for (int i = 0; i < 74; ++i) {
        const std::string path = fmt::format("{}/scape/meshes/mesh{:03d}.off", real, i);
        ReadOptions options;
        options.up = UpAxis::Auto, options.units = LengthUnit::Auto;
        FileFrame frame;
        readMesh(path, options, &frame);
        ++poses;
        EXPECT_TRUE(frame.up == UpAxis::X || frame.up == UpAxis::NegX) << path << ": " << frame.upReason;
        EXPECT_EQ(frame.units, LengthUnit::Metre) << path << ": " << frame.unitsReason;
        signRight += frame.up == UpAxis::X;
    }
    EXPECT_EQ(poses, 74);
    EXPECT_GE(signRight, 67) << "of 74 poses";
}

TEST(BodyFrame, UnitsThatNoStatureFitsAreRefusedNamingWhatEachWouldGive) {
    const std::string path = writeFile("tiny.xyz", "0 0 0\n0 0 0.1\n0.01 0 0.05\n");
    ReadOptions options;
    options.units = LengthUnit::Auto;
    const std::string message = readError(path, options);
    EXPECT_NE(message.find("cannot guess the length unit: the body is 0.1 file units tall (0.0001 m in mm"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("declare units"), std::string::npos) << message;
}

TEST(BodyFrame, SignedAxesParseAndName) {
    EXPECT_EQ(parseUpAxis("-Y"), UpAxis::NegY);
    EXPECT_EQ(parseUpAxis("+x"), UpAxis::X);
    EXPECT_EQ(parseUpAxis("auto"), UpAxis::Auto);
    EXPECT_STREQ(upAxisName(UpAxis::NegZ), "-z");
    EXPECT_THROW(parseUpAxis("w"), MeshIoError);
    EXPECT_THROW(metresPer(LengthUnit::Auto), MeshIoError);
}

} // namespace
} // namespace soma::io::test
