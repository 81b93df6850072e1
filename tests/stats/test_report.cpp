#include "nodes/stats/report.h"

#include "support.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

using namespace soma::stats;
namespace t = soma::stats::test;

namespace {

std::size_t count(const std::string& text, const std::string& what)
{
    std::size_t n = 0;
    for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
    return n;
}

Report validationReport()
{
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

}  // namespace

TEST(Report, HtmlIsSelfContainedWithPlots)
{
    const std::string html = validationReport().html();
    EXPECT_EQ(count(html, "<svg"), 2U);
    EXPECT_EQ(count(html, "class='regression'"), 1U);
    EXPECT_EQ(count(html, "class='loa'"), 2U);
    EXPECT_EQ(count(html, "class='point'"), 60U);
    EXPECT_NE(html.find("r = "), std::string::npos);
    EXPECT_NE(html.find("&lt;validation&gt;"), std::string::npos);  // title escaped
    EXPECT_EQ(html.find("<script"), std::string::npos);
    // No external resource: the only URL is the SVG namespace.
    const std::regex url("(src|href)\\s*=|@import|url\\(");
    EXPECT_FALSE(std::regex_search(html, url));
}

TEST(Report, CsvTablesKeepFullPrecision)
{
    const std::string dir = t::tempDir() + "/report_csv";
    const auto files = validationReport().writeCsvTables(dir);
    ASSERT_EQ(files.size(), 5U);
    std::ifstream in(dir + "/icc_waist.csv");
    std::string header, first;
    std::getline(in, header);
    std::getline(in, first);
    EXPECT_EQ(header, "form,mcgraw_wong,model,icc,F,df1,df2,p,ci_lower,ci_upper");
    EXPECT_EQ(first.rfind("\"ICC(1,1)\",ICC(1),", 0), 0U);  // the comma in the name is quoted
    // 10 significant digits survive: the ICC field has more than 4 digits after the point.
    EXPECT_TRUE(std::regex_search(first, std::regex(",0\\.[0-9]{6,},")));
}

TEST(Report, LoadsInHeadlessChromium)
{
    const char* candidates[] = {"chromium", "chromium-browser", "google-chrome"};
    std::string browser;
    for (const char* c : candidates)
        if (std::system((std::string("command -v ") + c + " >/dev/null 2>&1").c_str()) == 0) {
            browser = c;
            break;
        }
    if (browser.empty()) GTEST_SKIP() << "headless check skipped: chromium not installed (apt-get install chromium)";
    const std::string dir = t::tempDir() + "/report_html";
    const std::string page = dir + "/report.html";
    validationReport().writeHtml(page);
    const std::string dom = dir + "/dom.html";
    const std::string cmd = "timeout 120 " + browser +
                            " --headless --no-sandbox --disable-gpu --disable-background-networking"
                            " --disable-component-update --disable-sync --no-first-run"
                            " --user-data-dir=" + dir + "/profile --dump-dom file://" + page + " > " + dom +
                            " 2> " + dir + "/chromium.log";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << "chromium failed; see " << dir << "/chromium.log";
    std::ifstream in(dom);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string parsed = ss.str();
    // The DOM comes back from the browser's parser: the plots are there as SVG elements.
    EXPECT_NE(parsed.find("<title>Waist girth"), std::string::npos);
    EXPECT_EQ(count(parsed, "<svg"), 2U);
    EXPECT_NE(parsed.find("id=\"scatter_waist\""), std::string::npos);
    EXPECT_NE(parsed.find("id=\"ba_waist\""), std::string::npos);
    EXPECT_EQ(count(parsed, "<circle"), 60U);
    EXPECT_EQ(parsed.find("parsererror"), std::string::npos);
}
