#include "nodes/stats/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace soma::stats {

std::string formatNumber(double value, int digits) {
    if (std::isnan(value)) return "NA";
    if (std::isinf(value)) return value > 0 ? "Inf" : "-Inf";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, value);
    return buf;
}

std::string escapeHtml(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&#39;"; break;
        default: out += c;
        }
    }
    return out;
}

namespace {

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

} // namespace

ReportTable descriptivesTable(const std::string& id, const std::vector<std::string>& names,
                              const std::vector<Descriptives>& rows, int digits) {
    ReportTable t{
        id,
        "Descriptive statistics",
        {"measurement", "n", "mean", "sd", "se", "min", "q1", "median", "q3", "max", "skewness", "excess_kurtosis"},
        {},
        "SD with n - 1; quartiles type 7; G1/G2 skewness and kurtosis."};
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const Descriptives& d = rows[i];
        t.rows.push_back({names.at(i), std::to_string(d.n)});
        for (double v :
             {d.mean, d.sd, d.standardError, d.min, d.q1, d.median, d.q3, d.max, d.skewness, d.excessKurtosis})
            t.rows.back().push_back(formatNumber(v, digits));
    }
    return t;
}

ReportTable iccTable(const std::string& id, const std::string& measurement, const IccResult& icc, int digits) {
    ReportTable t{id,
                  "Intraclass correlation: " + measurement,
                  {"form", "mcgraw_wong", "model", "icc", "F", "df1", "df2", "p", "ci_lower", "ci_upper"},
                  {},
                  std::to_string(icc.anova.subjects) + " subjects, " + std::to_string(icc.anova.raters) + " raters; " +
                      formatNumber(icc.confidence * 100, 3) +
                      " % intervals (Shrout & Fleiss 1979; McGraw & Wong 1996)."};
    for (const IccEstimate& e : icc.estimates)
        t.rows.push_back({e.shroutFleissName, e.mcGrawWongName, e.model, formatNumber(e.value, digits),
                          formatNumber(e.f, digits), formatNumber(e.df1, digits), formatNumber(e.df2, digits),
                          formatNumber(e.p, digits), formatNumber(e.lower, digits), formatNumber(e.upper, digits)});
    return t;
}

ReportTable correlationTable(const std::string& id, const CorrelationMatrix& m, int digits) {
    ReportTable t{id,
                  std::string(m.method == CorrelationMethod::Pearson ? "Pearson" : "Spearman") + " correlation matrix",
                  {"variable"},
                  {},
                  "Each cell: r (p, n); pairwise deletion of missing values."};
    for (const auto& name : m.names) t.header.push_back(name);
    for (std::size_t a = 0; a < m.names.size(); ++a) {
        t.rows.push_back({m.names[a]});
        for (std::size_t b = 0; b < m.names.size(); ++b) {
            const auto i = static_cast<Eigen::Index>(a), j = static_cast<Eigen::Index>(b);
            t.rows.back().push_back(formatNumber(m.r(i, j), digits) + " (p " + formatNumber(m.p(i, j), digits) +
                                    ", n " + std::to_string(m.n(i, j)) + ")");
        }
    }
    return t;
}

ReportTable regressionTable(const std::string& id, const std::string& response, const LinearRegression& fit,
                            int digits) {
    ReportTable t{id,
                  "Linear regression of " + response,
                  {"term", "estimate", "se", "t", "p", "ci_lower", "ci_upper"},
                  {},
                  "n = " + std::to_string(fit.n) + ", R^2 = " + formatNumber(fit.rSquared, digits) +
                      ", adjusted R^2 = " + formatNumber(fit.adjustedRSquared, digits) + ", F(" +
                      formatNumber(fit.fDf1, 6) + ", " + formatNumber(fit.fDf2, 6) +
                      ") = " + formatNumber(fit.fStatistic, digits) + ", p = " + formatNumber(fit.fP, digits) + "."};
    for (const auto& c : fit.coefficients)
        t.rows.push_back({c.name, formatNumber(c.estimate, digits), formatNumber(c.standardError, digits),
                          formatNumber(c.t, digits), formatNumber(c.p, digits), formatNumber(c.ciLower, digits),
                          formatNumber(c.ciUpper, digits)});
    return t;
}

ReportTable blandAltmanTable(const std::string& id, const std::vector<std::string>& names,
                             const std::vector<BlandAltman>& rows, int digits) {
    ReportTable t{id,
                  "Bland-Altman agreement",
                  {"measurement", "n", "bias", "bias_ci_lower", "bias_ci_upper", "sd", "lower_loa",
                   "lower_loa_ci_lower", "lower_loa_ci_upper", "upper_loa", "upper_loa_ci_lower", "upper_loa_ci_upper",
                   "proportional_bias_slope", "proportional_bias_p"},
                  {},
                  "Limits of agreement and their CIs per Bland & Altman (1999)."};
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const BlandAltman& b = rows[i];
        t.rows.push_back({names.at(i), std::to_string(b.n)});
        for (double v : {b.bias.value, b.bias.lower, b.bias.upper, b.sdDifference, b.lowerLimit.value,
                         b.lowerLimit.lower, b.lowerLimit.upper, b.upperLimit.value, b.upperLimit.lower,
                         b.upperLimit.upper, b.proportionalBiasSlope, b.proportionalBiasP})
            t.rows.back().push_back(formatNumber(v, digits));
    }
    return t;
}

namespace {

// Plot frame in SVG user units; data are mapped linearly into the inner rectangle.
struct Frame {
    double width = 560, height = 380, left = 70, right = 20, top = 36, bottom = 52;
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1; // data range
    double px(double x) const { return left + (x - x0) / (x1 - x0) * (width - left - right); }
    double py(double y) const { return height - bottom - (y - y0) / (y1 - y0) * (height - top - bottom); }
};

// "Nice" tick step (1, 2 or 5 times a power of ten) for about five intervals.
double tickStep(double span) {
    const double raw = span / 5.0;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / magnitude;
    return magnitude * (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0);
}

void fitRange(double lo, double hi, double& outLo, double& outHi) {
    if (!(hi > lo)) { // a single value: open a window around it
        const double pad = lo == 0.0 ? 1.0 : std::fabs(lo) * 0.1;
        lo -= pad;
        hi += pad;
    }
    const double pad = (hi - lo) * 0.06;
    outLo = lo - pad;
    outHi = hi + pad;
}

std::string num(double v) { return formatNumber(v, 6); }

std::string axes(const Frame& f, const std::string& xLabel, const std::string& yLabel, const std::string& title) {
    std::ostringstream s;
    const double bottomY = f.height - f.bottom, rightX = f.width - f.right;
    s << "<rect x='" << f.left << "' y='" << f.top << "' width='" << rightX - f.left << "' height='" << bottomY - f.top
      << "' fill='#fff' stroke='#444'/>\n";
    const double xs = tickStep(f.x1 - f.x0), ys = tickStep(f.y1 - f.y0);
    for (double t = std::ceil(f.x0 / xs) * xs; t <= f.x1; t += xs) {
        const double x = f.px(t);
        s << "<line x1='" << num(x) << "' y1='" << bottomY << "' x2='" << num(x) << "' y2='" << bottomY + 5
          << "' stroke='#444'/><text x='" << num(x) << "' y='" << bottomY + 18 << "' text-anchor='middle' class='tick'>"
          << formatNumber(std::fabs(t) < xs * 1e-9 ? 0 : t, 6) << "</text>\n";
    }
    for (double t = std::ceil(f.y0 / ys) * ys; t <= f.y1; t += ys) {
        const double y = f.py(t);
        s << "<line x1='" << f.left - 5 << "' y1='" << num(y) << "' x2='" << f.left << "' y2='" << num(y)
          << "' stroke='#444'/><text x='" << f.left - 8 << "' y='" << num(y + 4) << "' text-anchor='end' class='tick'>"
          << formatNumber(std::fabs(t) < ys * 1e-9 ? 0 : t, 6) << "</text>\n";
    }
    s << "<text x='" << (f.left + rightX) / 2 << "' y='" << f.height - 10 << "' text-anchor='middle'>"
      << escapeHtml(xLabel) << "</text>\n"
      << "<text transform='translate(16," << (f.top + bottomY) / 2 << ") rotate(-90)' text-anchor='middle'>"
      << escapeHtml(yLabel) << "</text>\n"
      << "<text x='" << f.width / 2 << "' y='20' text-anchor='middle' class='title'>" << escapeHtml(title)
      << "</text>\n";
    return s.str();
}

std::string svgOpen(const Frame& f, const std::string& id, const std::string& kind) {
    std::ostringstream s;
    s << "<svg xmlns='http://www.w3.org/2000/svg' id='" << escapeHtml(id) << "' class='plot " << kind << "' width='"
      << f.width << "' height='" << f.height << "' viewBox='0 0 " << f.width << ' ' << f.height << "' role='img'>\n";
    return s.str();
}

std::string points(const Frame& f, const Sample& x, const Sample& y) {
    std::ostringstream s;
    for (Eigen::Index i = 0; i < x.size(); ++i)
        s << "<circle class='point' cx='" << num(f.px(x(i))) << "' cy='" << num(f.py(y(i)))
          << "' r='3' fill='#1f5fa8' fill-opacity='0.7'/>\n";
    return s.str();
}

std::string hline(const Frame& f, double y, const char* cls, const char* dash, const std::string& label) {
    std::ostringstream s;
    s << "<line class='" << cls << "' x1='" << f.left << "' x2='" << f.width - f.right << "' y1='" << num(f.py(y))
      << "' y2='" << num(f.py(y)) << "' stroke='#b22' stroke-width='1.5'"
      << (dash[0] ? std::string(" stroke-dasharray='") + dash + "'" : "") << "/>\n"
      << "<text x='" << f.width - f.right - 4 << "' y='" << num(f.py(y) - 4) << "' text-anchor='end' class='label'>"
      << escapeHtml(label) << "</text>\n";
    return s.str();
}

} // namespace

std::string scatterSvg(const ScatterPlot& plot) {
    if (plot.x.size() != plot.y.size() || plot.x.size() == 0)
        throw StatsError("scatter plot '" + plot.id + "': needs paired, non-empty data");
    Frame f;
    fitRange(plot.x.minCoeff(), plot.x.maxCoeff(), f.x0, f.x1);
    fitRange(plot.y.minCoeff(), plot.y.maxCoeff(), f.y0, f.y1);
    std::ostringstream s;
    s << svgOpen(f, plot.id, "scatter") << axes(f, plot.xLabel, plot.yLabel, plot.title) << points(f, plot.x, plot.y);
    if (plot.regressionLine && plot.x.size() >= 3) {
        const LinearRegression fit = simpleRegression(plot.x, plot.y, plot.xLabel);
        const double a = fit.coefficients[0].estimate, b = fit.coefficients[1].estimate;
        const double xa = plot.x.minCoeff(), xb = plot.x.maxCoeff();
        const Correlation r = pearson(plot.x, plot.y);
        s << "<line class='regression' x1='" << num(f.px(xa)) << "' y1='" << num(f.py(a + b * xa)) << "' x2='"
          << num(f.px(xb)) << "' y2='" << num(f.py(a + b * xb)) << "' stroke='#b22' stroke-width='2'/>\n"
          << "<text x='" << f.left + 8 << "' y='" << f.top + 18 << "' class='label'>r = " << formatNumber(r.r, 4)
          << ", n = " << r.n << ", y = " << formatNumber(a, 4) << (b < 0 ? " - " : " + ")
          << formatNumber(std::fabs(b), 4) << " x</text>\n";
    }
    s << "</svg>\n";
    return s.str();
}

std::string blandAltmanSvg(const BlandAltmanPlot& plot) {
    const BlandAltman& ba = plot.analysis;
    if (ba.means.size() == 0) throw StatsError("Bland-Altman plot '" + plot.id + "': no data");
    Frame f;
    fitRange(ba.means.minCoeff(), ba.means.maxCoeff(), f.x0, f.x1);
    const double lo = std::min(ba.differences.minCoeff(), ba.lowerLimit.lower);
    const double hi = std::max(ba.differences.maxCoeff(), ba.upperLimit.upper);
    fitRange(lo, hi, f.y0, f.y1);
    const std::string unit = plot.unit.empty() ? "" : " (" + plot.unit + ")";
    std::ostringstream s;
    s << svgOpen(f, plot.id, "bland-altman")
      << axes(f, "mean of the two methods" + unit, "difference" + unit, plot.title);
    // Shaded CIs of the bias and of each limit (Bland & Altman 1999, Fig. 2 style).
    for (const Interval* iv : {&ba.bias, &ba.lowerLimit, &ba.upperLimit})
        s << "<rect class='ci' x='" << f.left << "' width='" << f.width - f.right - f.left << "' y='"
          << num(f.py(iv->upper)) << "' height='" << num(f.py(iv->lower) - f.py(iv->upper))
          << "' fill='#b22' fill-opacity='0.10'/>\n";
    s << hline(f, ba.bias.value, "bias", "", "bias " + formatNumber(ba.bias.value, 4))
      << hline(f, ba.upperLimit.value, "loa", "6 4",
               "+" + formatNumber(ba.multiplier, 3) + " SD " + formatNumber(ba.upperLimit.value, 4))
      << hline(f, ba.lowerLimit.value, "loa", "6 4",
               "-" + formatNumber(ba.multiplier, 3) + " SD " + formatNumber(ba.lowerLimit.value, 4))
      << points(f, ba.means, ba.differences) << "</svg>\n";
    return s.str();
}

Report::Report(std::string title) : title_(std::move(title)) {}

void Report::addParagraph(std::string text) {
    paragraphs_.push_back(std::move(text));
    order_.push_back({Block::Paragraph, paragraphs_.size() - 1});
}

void Report::addTable(ReportTable table) {
    tables_.push_back(std::move(table));
    order_.push_back({Block::Table, tables_.size() - 1});
}

void Report::addScatter(ScatterPlot plot) {
    scatters_.push_back(std::move(plot));
    order_.push_back({Block::Scatter, scatters_.size() - 1});
}

void Report::addBlandAltman(BlandAltmanPlot plot) {
    agreements_.push_back(std::move(plot));
    order_.push_back({Block::Agreement, agreements_.size() - 1});
}

std::vector<std::string> Report::writeCsvTables(const std::string& directory) const {
    std::filesystem::create_directories(directory);
    std::vector<std::string> written;
    for (const ReportTable& t : tables_) {
        const std::string path = (std::filesystem::path(directory) / (t.id + ".csv")).string();
        std::ofstream out(path);
        if (!out) throw StatsError(path + ": cannot write");
        auto row = [&](const std::vector<std::string>& fields) {
            for (std::size_t i = 0; i < fields.size(); ++i) out << (i ? "," : "") << csvField(fields[i]);
            out << '\n';
        };
        row(t.header);
        for (const auto& r : t.rows) row(r);
        if (!out) throw StatsError(path + ": write failed");
        written.push_back(path);
    }
    return written;
}

namespace {

// HTML tables show 4 significant digits; the CSVs keep full precision.
std::string shortNumber(const std::string& cell) {
    char* end = nullptr;
    const double v = std::strtod(cell.c_str(), &end);
    if (cell.empty() || end != cell.c_str() + cell.size()) return cell;
    return formatNumber(v, 4);
}

std::string htmlTable(const ReportTable& t) {
    std::ostringstream s;
    s << "<section id='" << escapeHtml(t.id) << "'><h2>" << escapeHtml(t.title)
      << "</h2>\n<div class='scroll'><table>\n<thead><tr>";
    for (const auto& h : t.header) s << "<th>" << escapeHtml(h) << "</th>";
    s << "</tr></thead>\n<tbody>\n";
    for (const auto& r : t.rows) {
        s << "<tr>";
        for (const auto& c : r) s << "<td>" << escapeHtml(shortNumber(c)) << "</td>";
        s << "</tr>\n";
    }
    s << "</tbody></table></div>\n";
    if (!t.note.empty()) s << "<p class='note'>" << escapeHtml(t.note) << "</p>\n";
    s << "<p class='note'>Full precision: " << escapeHtml(t.id) << ".csv</p></section>\n";
    return s.str();
}

const char* kStyle = "body{font-family:sans-serif;margin:2em;color:#222;max-width:70em}"
                     // A table wider than the window scrolls inside its box; the page itself never does.
                     ".scroll{overflow-x:auto;max-width:100%}table{border-collapse:collapse;margin:0.5em 0}"
                     "th,td{border:1px solid #bbb;padding:0.2em 0.5em;text-align:right}"
                     "th{background:#eee}td:first-child{text-align:left}"
                     ".note{color:#555;font-size:0.9em}svg.plot{margin:0.5em 1em 0.5em 0;max-width:100%;height:auto}"
                     "svg text{font-family:sans-serif;font-size:12px}svg .tick{font-size:10px}"
                     "svg .title{font-size:14px;font-weight:bold}svg .label{fill:#b22}";

} // namespace

std::string Report::html() const {
    std::ostringstream s;
    s << "<!DOCTYPE html>\n<html lang='en'>\n<head>\n<meta charset='utf-8'>\n<title>" << escapeHtml(title_)
      << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>" << escapeHtml(title_) << "</h1>\n";
    for (const Block& b : order_) {
        switch (b.kind) {
        case Block::Paragraph: s << "<p>" << escapeHtml(paragraphs_[b.index]) << "</p>\n"; break;
        case Block::Table: s << htmlTable(tables_[b.index]); break;
        case Block::Scatter: s << "<figure>" << scatterSvg(scatters_[b.index]) << "</figure>\n"; break;
        case Block::Agreement: s << "<figure>" << blandAltmanSvg(agreements_[b.index]) << "</figure>\n"; break;
        }
    }
    s << "</body>\n</html>\n";
    return s.str();
}

void Report::writeHtml(const std::string& path) const {
    const std::filesystem::path p(path);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    std::ofstream out(path);
    if (!out) throw StatsError(path + ": cannot write");
    out << html();
    if (!out) throw StatsError(path + ": write failed");
}

} // namespace soma::stats
