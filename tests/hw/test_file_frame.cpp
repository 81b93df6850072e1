// acquire.file's default units and up axis: virtual scans (open, with the floor patch the
// scanner sees around the feet) written in every axis and unit are read back as they were.
#include "tests/io/io_test_util.h"
#include "hw/scanner/scan_export.h"
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "io/body_frame.h"

#include <spdlog/fmt/fmt.h>

namespace soma::io::test {
namespace {

hw::Scan smallScan(const char* preset, const char* pose) {
    hw::ScannerParameters sp;
    sp.imageHeight = 150, sp.imageWidth = 81, sp.maxEdge = 0.03;
    hw::Subject subject = hw::makeBodySubject(hw::bodyPreset(preset), hw::posePreset(pose), {0.01, 3});
    return hw::scanSubject(subject, sp, 7);
}

TEST(FileFrame, VirtualScansWithTheirFloorAreGuessedInEveryAxisAndUnit) {
    for (auto [preset, pose] : {std::pair{"female-obese", "standard"}, std::pair{"male-athletic", "arms-relaxed"}}) {
        const Mesh scan = smallScan(preset, pose).mesh;
        for (UpAxis up : {UpAxis::X, UpAxis::Y, UpAxis::Z, UpAxis::NegX, UpAxis::NegY, UpAxis::NegZ})
            for (LengthUnit units : {LengthUnit::Millimetre, LengthUnit::Centimetre, LengthUnit::Metre}) {
                const std::string path = scratchPath("scan.ply");
                writeMesh(path, hw::toFileFrame(scan, up, units));
                ReadOptions options;
                options.up = UpAxis::Auto, options.units = LengthUnit::Auto;
                FileFrame frame;
                readMesh(path, options, &frame);
                const std::string where = fmt::format("{} {} written {} up in {}: {}", preset, pose, upAxisName(up),
                                                      lengthUnitName(units), frame.upReason);
                EXPECT_EQ(frame.up, up) << where;
                EXPECT_EQ(frame.units, units) << where << "; " << frame.unitsReason;
                EXPECT_TRUE(frame.confident) << where;
            }
    }
}

} // namespace
} // namespace soma::io::test
