#include "nodes/measure/qc_page.h"

#include "nodes/measure/body_views.h"
#include "nodes/segment/frame_table.h"
#include "nodes/stats/report.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace soma::measure {

namespace {

using stats::escapeHtml;

std::vector<std::string> splitIssues(const std::string& issues) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (start < issues.size()) {
        std::size_t end = issues.find("; ", start);
        if (end == std::string::npos) end = issues.size();
        if (end > start) parts.push_back(issues.substr(start, end - start));
        start = end + 2;
    }
    return parts;
}

std::string cell(const nodes::Table& t, const std::string& column) {
    if (!t.has(column)) return "";
    const nodes::TableColumn& c = t.column(column);
    if (c.isText) return c.texts.at(0);
    return std::isnan(c.numbers.at(0)) ? "missing"
                                       : fmt::format("{:.4g}{}{}", c.numbers.at(0), c.unit.empty() ? "" : " ", c.unit);
}

// A picture with the trunk axis and its levels drawn over it (an SVG laid over the PNG, both in
// the picture's pixels).
std::string viewFigure(const io::Mesh& body, const segment::TrunkFrame& f, const nodes::Table* summary,
                       const ViewAxes& axes, const std::string& caption, int height, double* fillShare) {
    const BodyView view = renderBodyView(body, axes, height);
    *fillShare = view.bodyPixels ? double(view.fillPixels) / double(view.bodyPixels) : 0;
    std::ostringstream svg;
    auto line = [&](const segment::Vec3& a, const segment::Vec3& b, const char* cls) {
        const Eigen::Vector2d p = view.toPixel(a, axes), q = view.toPixel(b, axes);
        svg << fmt::format("<line class='{}' x1='{:.1f}' y1='{:.1f}' x2='{:.1f}' y2='{:.1f}'/>", cls, p.x(), p.y(),
                           q.x(), q.y());
    };
    line(f.origin - 0.08 * f.axis, f.origin + (f.neck + 0.08) * f.axis, "axis");
    // Levels across the trunk: as wide as its lateral limits seen from the front, 0.2 m from the side.
    const segment::Vec3 across =
        std::abs(axes.right.dot(f.left)) > 0.5 ? f.left * std::max(f.lateralHalfWidth, 0.1) : f.anterior * 0.2;
    std::vector<std::pair<std::string, double>> levels = {
        {"crotch", f.crotch}, {"axilla", f.axilla}, {"shoulder", f.shoulder}, {"neck", f.neck}};
    if (summary && summary->has("waist_level") && std::isfinite(summary->numbers("waist_level").at(0)))
        levels.push_back({"waist", summary->numbers("waist_level").at(0)});
    if (summary && summary->has("hip_level") && std::isfinite(summary->numbers("hip_level").at(0)))
        levels.push_back({"hip", summary->numbers("hip_level").at(0)});
    for (const auto& [name, level] : levels) {
        const segment::Vec3 centre = f.origin + level * f.axis;
        line(centre - across, centre + across, name == "waist" || name == "hip" ? "tape" : "level");
        const Eigen::Vector2d at = view.toPixel(centre + across, axes);
        svg << fmt::format("<text x='{:.1f}' y='{:.1f}'>{}</text>", at.x() + 3, at.y() + 4, name);
    }
    return fmt::format(
        "<figure><div class='view' style='width:{0}px;height:{1}px'><img alt='{2}' width='{0}' height='{1}' "
        "src='data:image/png;base64,{3}'><svg width='{0}' height='{1}' viewBox='0 0 {0} {1}'>{4}</svg></div>"
        "<figcaption>{2}</figcaption></figure>\n",
        view.width, view.height, escapeHtml(caption), base64(encodePng(view)), svg.str());
}

std::string legend() {
    std::string html = "<p class='legend'>";
    const std::pair<int, const char*> parts[] = {{1, "head"},      {2, "trunk"},    {3, "left arm"},
                                                 {4, "right arm"}, {5, "left leg"}, {6, "right leg"}};
    for (const auto& [label, name] : parts) {
        const auto c = partColour(label);
        html += fmt::format("<span><i style='background:rgb({},{},{})'></i>{}</span>", c[0], c[1], c[2], name);
    }
    return html +
           fmt::format(
               "<span><i style='background:rgb({},{},{})'></i>fill (surface the remesh invented over holes)</span>"
               "<span><i class='axisKey'></i>trunk axis</span><span><i class='tapeKey'></i>waist and hip "
               "tapes</span></p>\n",
               kFillColour[0], kFillColour[1], kFillColour[2]);
}

std::string table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                  const std::vector<bool>& flagged = {}) {
    std::string html = "<div class='scroll'><table><tr>";
    for (const std::string& h : header) html += "<th>" + escapeHtml(h) + "</th>";
    html += "</tr>\n";
    for (std::size_t r = 0; r < rows.size(); ++r) {
        html += r < flagged.size() && flagged[r] ? "<tr class='flagged'>" : "<tr>";
        for (const std::string& c : rows[r]) html += "<td>" + escapeHtml(c) + "</td>";
        html += "</tr>\n";
    }
    return html + "</table></div>\n";
}

const char* kStyle =
    "body{font-family:sans-serif;margin:1.5em;color:#222;max-width:75em}h2{margin-top:1.5em}"
    ".verdict{padding:0.6em 1em;border-radius:4px;font-weight:bold}.ok{background:#dff3e0}.bad{background:#fbe0e0}"
    ".views{display:flex;flex-wrap:wrap;gap:1.5em}figure{margin:0}figcaption{text-align:center;color:#555}"
    ".view{position:relative;max-width:100%}.view img,.view svg{position:absolute;left:0;top:0}"
    "svg line{stroke-width:1.5}svg .axis{stroke:#111;stroke-dasharray:6 3}svg .level{stroke:#333}svg "
    ".tape{stroke:#d11;stroke-width:2}"
    "svg text{font-size:11px;fill:#111}"
    ".legend span{margin-right:1.2em;white-space:nowrap}.legend "
    "i{display:inline-block;width:0.9em;height:0.9em;margin-right:0.3em;"
    "vertical-align:middle}.axisKey{border-top:2px dashed #111;height:0!important}.tapeKey{border-top:2px solid "
    "#d11;height:0!important}"
    ".scroll{overflow-x:auto;max-width:100%}table{border-collapse:collapse;margin:0.5em 0}"
    "th,td{border:1px solid #bbb;padding:0.2em 0.5em;text-align:left}th{background:#eee}tr.flagged "
    "td{background:#fbe0e0}"
    ".plot svg{max-width:100%;height:auto}";

} // namespace

std::vector<QcMeasurement> qcMeasurements(const nodes::Table& summary) {
    const std::vector<std::string> issues = splitIssues(summary.has("issues") ? summary.text("issues").at(0) : "");
    const std::string implausible = summary.has("implausible") ? " " + summary.text("implausible").at(0) + " " : "";
    std::vector<QcMeasurement> rows;
    for (const nodes::TableColumn& c : summary.columns()) {
        if (c.isText || c.name == "reliable") continue;
        QcMeasurement m{c.name, c.unit, cell(summary, c.name), "ok", ""};
        if (std::isnan(c.numbers.at(0))) m.flag = "missing", m.value = "missing";
        if (implausible.find(" " + c.name + " ") != std::string::npos) m.flag = "implausible";
        for (const std::string& issue : issues)
            if (issue.rfind(c.name + " ", 0) == 0 || issue.rfind(c.name + ":", 0) == 0)
                m.reason += (m.reason.empty() ? "" : "; ") + issue;
        rows.push_back(std::move(m));
    }
    return rows;
}

std::string qcPageHtml(const QcInputs& in) {
    if (!in.body || !in.frame) throw std::invalid_argument("a QC page needs the segmented body and its frame");
    const segment::TrunkFrame f = segment::frameFromTable(*in.frame); // throws for another table
    const nodes::Table* verdictTable = in.summary ? in.summary : in.frame;
    const bool reliable = verdictTable->numbers("reliable").at(0) == 1.0;
    const std::vector<std::string> reasons = splitIssues(verdictTable->text("issues").at(0));
    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><meta name='viewport' "
            "content='width=device-width'>"
         << "<title>QC: " << escapeHtml(in.title) << "</title><style>" << kStyle << "</style></head><body>\n"
         << "<h1>Quality control: " << escapeHtml(in.title) << "</h1>\n";
    if (const nodes::Table* s = in.scanFrame; s && s->has("file"))
        html << "<p>Scan file " << escapeHtml(cell(*s, "file")) << ", read in " << escapeHtml(cell(*s, "units")) << " ("
             << escapeHtml(cell(*s, "units_reason")) << ") with " << escapeHtml(cell(*s, "up")) << " up ("
             << escapeHtml(cell(*s, "up_reason")) << "); " << escapeHtml(cell(*s, "height")) << " tall as read.</p>\n";
    html << "<p class='verdict " << (reliable ? "ok'>Reliable: every check passed." : "bad'>Not reliable:") << "</p>\n";
    if (!reasons.empty()) {
        html << "<ul class='reasons'>";
        for (const std::string& r : reasons) html << "<li>" << escapeHtml(r) << "</li>";
        html << "</ul>\n";
    }
    double fillFront = 0, fillSide = 0;
    html << "<h2>Segmented body</h2>\n<div class='views'>"
         << viewFigure(*in.body, f, in.summary, ViewAxes::looking(f.anterior), "front", in.viewHeight, &fillFront)
         << viewFigure(*in.body, f, in.summary, ViewAxes::looking(f.left), "left side", in.viewHeight, &fillSide)
         << "</div>\n"
         << legend();
    if (in.body->scalars.count("measured"))
        html << fmt::format("<p>Fill: {:.1f}% of the surface seen from the front, {:.1f}% from the side.</p>\n",
                            100 * fillFront, 100 * fillSide);
    if (in.summary) {
        std::vector<std::vector<std::string>> rows;
        std::vector<bool> flagged;
        for (const QcMeasurement& m : qcMeasurements(*in.summary)) {
            rows.push_back({m.name, m.value, m.flag, m.reason});
            flagged.push_back(m.flag == "implausible");
        }
        html << "<h2>Trunk measurements</h2>\n" << table({"measurement", "value", "flag", "reason"}, rows, flagged);
    }
    if (in.details && in.details->has("id")) {
        std::vector<std::vector<std::string>> rows;
        std::vector<bool> flagged;
        const std::size_t n = in.details->rowCount();
        for (std::size_t r = 0; r < n; ++r) {
            const double v = in.details->numbers("value").at(r);
            const std::string& status = in.details->text("status").at(r);
            const std::string qc = in.details->has("qc") ? in.details->text("qc").at(r) : "";
            rows.push_back({in.details->text("id").at(r), in.details->text("table1").at(r),
                            std::isnan(v) ? "missing" : fmt::format("{:.1f} mm", v), status, qc});
            flagged.push_back(status != "measured" || (qc != "ok" && !qc.empty()));
        }
        html << "<h2>Table 1</h2>\n" << table({"id", "measurement", "value", "status", "QC"}, rows, flagged);
    }
    if (in.quality) {
        std::vector<std::vector<std::string>> rows;
        for (const nodes::TableColumn& c : in.quality->columns()) rows.push_back({c.name, cell(*in.quality, c.name)});
        html << "<h2>Remesh fidelity</h2>\n" << table({"quantity", "value"}, rows);
    }
    if (const std::size_t svg = in.profileSvg.find("<svg"); svg != std::string::npos) // without an XML declaration
        html << "<h2>Trunk profiles</h2>\n<div class='plot'>" << in.profileSvg.substr(svg) << "</div>\n";
    html << "</body></html>\n";
    return html.str();
}

} // namespace soma::measure
