#include "nodes/stats/report.h"

#include "tests/nodes/stats/support.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

using namespace soma::stats;
namespace t = soma::stats::test;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
    return n;
}

Report validationReport() {
    const auto [scan, tape] = t::scanVsTape(30, 7u);
    const Eigen::MatrixXd raters = t::waistGirths(30, 3, 3u);
    Report report("Waist girth: scan vs tape <validation>");
    report.addParagraph("30 subjects, 3 raters; differences are scan - tape.");
    report.addTable(descriptivesTable("descriptives", {"scan", "tape"}, {describe(scan), describe(tape)}));
    report.addTable(iccTable("icc_waist", "waist", intraclassCorrelation(raters)));
    const BlandAltman ba = blandAltman(scan, tape);
    report.addTable(blandAltmanTable("bland_altman", {"waist"}, {ba}));
    report.addTable(regressionTable("regression", "tape", simpleRegression(scan, tape, "scan")));
    Eigen::MatrixXd data(30, 2);
    data << scan, tape;
    report.addTable(correlationTable("correlations", correlationMatrix(data, {"scan", "tape"})));
    report.addScatter({"scatter_waist", "Tape vs scan waist", "scan waist (cm)", "tape waist (cm)", scan, tape, true});
    report.addBlandAltman({"ba_waist", "Bland-Altman: waist", "cm", ba});
    return report;
}

} // namespace

TEST(Report, HtmlIsSelfContainedWithPlots) {
    const std::string html = validationReport().html();
    EXPECT_EQ(count(html, "<svg"), 2U);
    EXPECT_EQ(count(html, "class='regression'"), 1U);
    EXPECT_EQ(count(html, "class='loa'"), 2U);
    EXPECT_EQ(count(html, "class='point'"), 60U);
    EXPECT_NE(html.find("r = "), std::string::npos);
    EXPECT_NE(html.find("&lt;validation&gt;"), std::string::npos); // title escaped
    EXPECT_EQ(html.find("<script"), std::string::npos);
    // No external resource: the only URL is the SVG namespace.
    const std::regex url("(src|href)\\s*=|@import|url\\(");
    EXPECT_FALSE(std::regex_search(html, url));
}

TEST(Report, CsvTablesKeepFullPrecision) {
    const std::string dir = t::tempDir() + "/report_csv";
    const auto files = validationReport().writeCsvTables(dir);
    ASSERT_EQ(files.size(), 5U);
    std::ifstream in(dir + "/icc_waist.csv");
    std::string header, first;
    std::getline(in, header);
    std::getline(in, first);
    EXPECT_EQ(header, "form,mcgraw_wong,model,icc,F,df1,df2,p,ci_lower,ci_upper");
    EXPECT_EQ(first.rfind("\"ICC(1,1)\",ICC(1),", 0), 0U); // the comma in the name is quoted
    // 10 significant digits survive: the ICC field has more than 4 digits after the point.
    EXPECT_TRUE(std::regex_search(first, std::regex(",0\\.[0-9]{6,},")));
}

std::string findBrowser() {
    const char* candidates[] = {"chromium", "chromium-browser", "google-chrome"};
    for (const char* c : candidates)
        if (std::system((std::string("command -v ") + c + " >/dev/null 2>&1").c_str()) == 0) return c;
    return "";
}

// The page's DOM after the browser's parser and scripts ran, in a window `width` pixels wide.
std::string dumpDom(const std::string& browser, const std::string& dir, const std::string& page, int width) {
    const std::string dom = dir + "/dom.html";
    const std::string cmd = "timeout 120 " + browser +
                            " --headless --no-sandbox --disable-gpu --disable-background-networking"
                            " --disable-component-update --disable-sync --no-first-run --window-size=" +
                            std::to_string(width) + ",800 --user-data-dir=" + dir + "/profile --dump-dom file://" +
                            page + " > " + dom + " 2> " + dir + "/chromium.log";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << "chromium failed; see " << dir << "/chromium.log";
    std::ifstream in(dom);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Width of a PNG file from its IHDR chunk (bytes 16-19, big endian); 0 when not a PNG.
int pngWidth(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char header[24] = {};
    in.read(reinterpret_cast<char*>(header), sizeof header);
    if (!in || header[1] != 'P' || header[2] != 'N' || header[3] != 'G') return 0;
    return (header[16] << 24) | (header[17] << 16) | (header[18] << 8) | header[19];
}

// A report with plots and a 28-column table, at the common window widths: the page never
// scrolls sideways (the table scrolls inside its box, the plots shrink to fit), checked in the
// DOM and kept as screenshots beside the page.
TEST(Report, ReadsWellAt800And1400PixelsWideTablesScrollPlotsFit) {
    const std::string browser = findBrowser();
    if (browser.empty()) GTEST_SKIP() << "headless check skipped: chromium not installed (apt-get install chromium)";
    Report report = validationReport();
    ReportTable wide;
    wide.id = "wide";
    wide.title = "One row, 28 columns";
    std::vector<std::string> row;
    for (int c = 0; c < 28; ++c) {
        wide.header.push_back("measurement number " + std::to_string(c) + " [mm]");
        row.push_back(std::to_string(1000.125 + c));
    }
    wide.rows.push_back(row);
    report.addTable(wide);
    const std::string dir = t::tempDir() + "/report_widths";
    const std::string page = dir + "/report.html";
    report.writeHtml(page);
    // The measurement: the page's, the widest table's and the widest plot's widths, written into
    // the DOM by a script.
    std::string html;
    {
        std::ifstream in(page);
        std::stringstream ss;
        ss << in.rdbuf();
        html = ss.str();
    }
    const std::string probe =
        "<script>let t = 0, p = 0;"
        "document.querySelectorAll('table').forEach(e => t = Math.max(t, e.scrollWidth));"
        "document.querySelectorAll('svg').forEach(e => p = Math.max(p, e.getBoundingClientRect().right));"
        "document.body.setAttribute('data-widths', document.documentElement.scrollWidth + ' ' + window.innerWidth + ' "
        "' + t + ' ' + "
        "Math.ceil(p));</script>";
    html.insert(html.find("</body>"), probe);
    std::ofstream(dir + "/probe.html") << html;
    for (int width : {800, 1400}) {
        const std::string dom = dumpDom(browser, dir, dir + "/probe.html", width);
        std::smatch m;
        ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-widths=\"(\\d+) (\\d+) (\\d+) (\\d+)\"")))
            << dom.substr(0, 400);
        const int pageWidth = std::stoi(m[1]), window = std::stoi(m[2]), table = std::stoi(m[3]),
                  plot = std::stoi(m[4]);
        EXPECT_EQ(window, width);
        EXPECT_GT(table, window) << "the table must be wider than the window for this test to mean anything";
        EXPECT_LE(pageWidth, window) << "the page scrolls sideways at " << width << " px";
        EXPECT_LE(plot, window) << "a plot runs off the page at " << width << " px";
        const std::string shot = dir + "/report_" + std::to_string(width) + ".png";
        const std::string cmd = "timeout 120 " + browser +
                                " --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run"
                                " --window-size=" +
                                std::to_string(width) + ",1600 --user-data-dir=" + dir +
                                "/profile --screenshot=" + shot + " file://" + page + " > " + dir + "/shot.log 2>&1";
        EXPECT_EQ(std::system(cmd.c_str()), 0) << "see " << dir << "/shot.log";
        EXPECT_EQ(pngWidth(shot), width) << shot;
        std::printf(
            "  %d px: page %d px wide, widest table %d px (scrolls in its box), plots end at %d px; screenshot %s\n",
            width, pageWidth, table, plot, shot.c_str());
    }
}

TEST(Report, LoadsInHeadlessChromium) {
    const std::string browser = findBrowser();
    if (browser.empty()) GTEST_SKIP() << "headless check skipped: chromium not installed (apt-get install chromium)";
    const std::string dir = t::tempDir() + "/report_html";
    const std::string page = dir + "/report.html";
    validationReport().writeHtml(page);
    const std::string parsed = dumpDom(browser, dir, page, 1000);
    // The DOM comes back from the browser's parser: the plots are there as SVG elements.
    EXPECT_NE(parsed.find("<title>Waist girth"), std::string::npos);
    EXPECT_EQ(count(parsed, "<svg"), 2U);
    EXPECT_NE(parsed.find("id=\"scatter_waist\""), std::string::npos);
    EXPECT_NE(parsed.find("id=\"ba_waist\""), std::string::npos);
    EXPECT_EQ(count(parsed, "<circle"), 60U);
    EXPECT_EQ(parsed.find("parsererror"), std::string::npos);
}
