// The QC page (measure.qc_page): its pictures against boxes of known size, its PNG against
// libpng's own decoder, base64 against RFC 4648's vectors, each reason beside its value, and the
// default job's page as headless Chromium lays it out.
#include "nodes/measure/body_views.h"
#include "nodes/measure/qc_page.h"
#include "nodes/values/table_value.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace soma;

namespace {

// An axis-aligned box, 12 triangles wound outward, every vertex with `label` and `measured`.
void addBox(io::Mesh& mesh, const io::Vec3f& lo, const io::Vec3f& hi, int label, float measured) {
    const auto base = std::uint32_t(mesh.positions.size());
    for (int k = 0; k < 8; ++k) {
        mesh.positions.push_back({k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]});
        mesh.labels.push_back(label);
        mesh.scalars["measured"].push_back(measured);
    }
    const std::uint32_t faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& f : faces) mesh.triangles.push_back({base + f[0], base + f[1], base + f[2]});
}

std::size_t countColour(const measure::BodyView& v, const std::array<std::uint8_t, 3>& base, int row = -1) {
    std::size_t n = 0;
    for (int y = 0; y < v.height; ++y) {
        if (row >= 0 && y != row) continue;
        for (int x = 0; x < v.width; ++x) {
            const std::uint8_t* p = &v.rgb[3 * (std::size_t(y) * v.width + x)];
            // Shaded: a multiple (0.35-1) of the base colour, the same for the three channels.
            const double k = double(p[0]) / base[0];
            if (k >= 0.3 && k <= 1.01 && std::abs(p[1] - k * base[1]) <= 1.5 && std::abs(p[2] - k * base[2]) <= 1.5)
                ++n;
        }
    }
    return n;
}

// Two boxes side by side seen from the front (-y): 0.2 m measured trunk, 0.2 m fill, 1.6 m tall.
// Their picture is as wide and tall as they are at the view's scale (within a pixel at each
// edge), and the fill is half the body's pixels.
TEST(BodyViews, ABoxIsDrawnAtScaleAndItsFillInItsOwnColour) {
    io::Mesh mesh;
    addBox(mesh, {-0.2f, -0.1f, 0.f}, {0.f, 0.1f, 1.6f}, 2, 1.f);
    addBox(mesh, {0.f, -0.1f, 0.f}, {0.2f, 0.1f, 1.6f}, 2, 0.f);
    const measure::ViewAxes front = measure::ViewAxes::looking({0, -1, 0});
    const measure::BodyView v = measure::renderBodyView(mesh, front, 400, 0.05);
    EXPECT_NEAR(v.scale, 400 / 1.7, 1e-4); // positions are floats
    const int mid = v.height / 2;
    EXPECT_NEAR(double(countColour(v, measure::partColour(2), mid)), 0.2 * v.scale, 2.0);
    EXPECT_NEAR(double(countColour(v, measure::kFillColour, mid)), 0.2 * v.scale, 2.0);
    EXPECT_NEAR(double(v.bodyPixels), 0.4 * 1.6 * v.scale * v.scale, 2 * (0.4 + 1.6) * v.scale);
    EXPECT_NEAR(double(v.fillPixels) / double(v.bodyPixels), 0.5, 0.01);
    // Seen from the front, +x (the viewer's right here) is on the right: the fill box.
    const Eigen::Vector2d fillCentre = v.toPixel({0.1, 0, 0.8}, front);
    const std::uint8_t* p = &v.rgb[3 * (std::size_t(fillCentre.y()) * v.width + std::size_t(fillCentre.x()))];
    EXPECT_GT(p[0], p[2]) << "the fill is pink, the trunk blue";
    EXPECT_THROW(measure::renderBodyView(io::Mesh{}, front, 400), std::invalid_argument);
}

TEST(BodyViews, PngDecodesToTheSamePixelsWithLibpng) {
    io::Mesh mesh;
    addBox(mesh, {-0.2f, -0.1f, 0.f}, {0.2f, 0.1f, 1.f}, 5, 1.f);
    const measure::BodyView v = measure::renderBodyView(mesh, measure::ViewAxes::looking({1, 0, 0}), 120);
    const std::string png = measure::encodePng(v);
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    ASSERT_TRUE(png_image_begin_read_from_memory(&image, png.data(), png.size())) << image.message;
    image.format = PNG_FORMAT_RGB;
    std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image));
    ASSERT_TRUE(png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) << image.message;
    EXPECT_EQ(int(image.width), v.width);
    EXPECT_EQ(int(image.height), v.height);
    EXPECT_EQ(pixels, v.rgb);
}

TEST(BodyViews, Base64MatchesRfc4648) {
    const std::pair<const char*, const char*> vectors[] = {{"", ""},
                                                           {"f", "Zg=="},
                                                           {"fo", "Zm8="},
                                                           {"foo", "Zm9v"},
                                                           {"foob", "Zm9vYg=="},
                                                           {"fooba", "Zm9vYmE="},
                                                           {"foobar", "Zm9vYmFy"}};
    for (const auto& [in, out] : vectors) EXPECT_EQ(measure::base64(in), out) << in;
    EXPECT_EQ(measure::base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

// A subject whose hip tape spans legs apart and whose waist sits below its hip: each of the two
// flagged values carries its own reason, the others none.
TEST(QcPage, EachPlausibilityReasonStandsBesideItsValue) {
    nodes::Table summary;
    summary.addNumbers("waist_girth", "m", {0.85})
        .addNumbers("hip_girth", "m", {1.31})
        .addNumbers("waist_level", "m", {0.02});
    summary.addNumbers("hip_level", "m", {0.05})
        .addNumbers("weight", "kg", {std::nan("")})
        .addNumbers("reliable", "", {0});
    summary.addText(
        "issues", {"arm surfaces differ left to right (ratio 0.22); hip_girth: the hip tape 1.31 m spans a gap between "
                   "the legs; waist_level: waist at 0.020 m, not above the hip at 0.050 m"});
    summary.addText("implausible", {"hip_girth waist_level"});
    const std::vector<measure::QcMeasurement> rows = measure::qcMeasurements(summary);
    ASSERT_EQ(rows.size(), 5u); // reliable is the verdict, not a measurement
    EXPECT_EQ(rows[0].flag, "ok");
    EXPECT_EQ(rows[0].reason, "");
    EXPECT_EQ(rows[1].flag, "implausible");
    EXPECT_EQ(rows[1].reason, "hip_girth: the hip tape 1.31 m spans a gap between the legs");
    EXPECT_EQ(rows[2].flag, "implausible");
    EXPECT_EQ(rows[2].reason, "waist_level: waist at 0.020 m, not above the hip at 0.050 m");
    EXPECT_EQ(rows[4].flag, "missing");
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string findBrowser() {
    for (const char* c : {"chromium", "chromium-browser", "google-chrome"})
        if (std::system((std::string("command -v ") + c + " >/dev/null 2>&1").c_str()) == 0) return c;
    return "";
}

// The default job (coarse scanner and voxel for time) writes qc.page.html beside its tables. In
// headless Chromium at 800 px: both pictures decode at their declared size, the page does not
// scroll sideways, and the page shows the summary's verdict and waist girth.
TEST(QcPage, TheDefaultJobsPageLoadsInChromiumWithItsPicturesVerdictAndValues) {
    const std::string browser = findBrowser();
    if (browser.empty()) GTEST_SKIP() << "headless check skipped: chromium not installed (apt-get install chromium)";
    const fs::path dir = fs::temp_directory_path() / ("soma_qc_page_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string run =
        "cd '" + dir.string() +
        "' && '" SOMA_BINARY "' run '" SOMA_PIPELINES "/anthropometry.yaml' --cache cache "
        "--set scan.preset=female-average scan.pose=standard scan.seed=3 scan.resolution=200 voxel=0.008 "
        "--quiet > run.log 2>&1";
    ASSERT_EQ(std::system(run.c_str()), 0) << slurp(dir / "run.log");
    const fs::path results = dir / "results" / "anthropometry";
    const nodes::Table summary = nodes::readTableCsv(results / "trunk.summary.csv");
    std::string html = slurp(results / "qc.page.html");
    ASSERT_FALSE(html.empty());
    EXPECT_EQ(html.find("<script"), std::string::npos) << "the page runs no scripts";
    EXPECT_FALSE(std::regex_search(html, std::regex("(src|href)=['\"]?https?:|url\\(|@import")))
        << "the page fetches nothing";
    char waist[64];
    std::snprintf(waist, sizeof waist, "<td>waist_girth</td><td>%.4g m</td>", summary.numbers("waist_girth").at(0));
    EXPECT_NE(html.find(waist), std::string::npos) << waist;
    const bool reliable = summary.numbers("reliable").at(0) == 1;
    EXPECT_NE(html.find(reliable ? "Reliable: every check passed." : "Not reliable:"), std::string::npos);
    // The probe writes what the browser laid out into the DOM.
    const std::string probe =
        "<script>let ok = 0; document.querySelectorAll('img').forEach(i => ok += i.complete && i.naturalWidth == "
        "i.width && "
        "i.naturalHeight == i.height && i.width > 50);"
        "document.body.setAttribute('data-probe', document.querySelectorAll('img').length + ' ' + ok + ' ' + "
        "document.documentElement.scrollWidth + ' ' + window.innerWidth);</script>";
    html.insert(html.find("</body>"), probe);
    std::ofstream(dir / "probe.html") << html;
    const std::string cmd = "timeout 120 " + browser +
                            " --headless --no-sandbox --disable-gpu --no-first-run --window-size=800,900 "
                            "--user-data-dir='" +
                            (dir / "profile").string() + "' --dump-dom 'file://" + (dir / "probe.html").string() +
                            "' > '" + (dir / "dom.html").string() + "' 2> '" + (dir / "chromium.log").string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir / "chromium.log");
    const std::string dom = slurp(dir / "dom.html");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-probe=\"(\\d+) (\\d+) (\\d+) (\\d+)\"")))
        << dom.substr(0, 300);
    EXPECT_EQ(m[1], "2");
    EXPECT_EQ(m[2], "2") << "a picture did not decode at its size";
    EXPECT_LE(std::stoi(m[3]), std::stoi(m[4])) << "the page scrolls sideways at 800 px";
    fs::remove_all(dir);
}

} // namespace
