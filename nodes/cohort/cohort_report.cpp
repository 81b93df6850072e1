#include "nodes/cohort/cohort_report.h"

#include "nodes/stats/report.h"

#include <fmt/format.h>

#include <cmath>
#include <set>

namespace soma::nodes::cohort {
namespace {

using stats::ReportTable;

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string label(const TableColumn& c) { return c.unit.empty() ? c.name : c.name + " [" + c.unit + "]"; }

/// The subjects whose run succeeded.
std::vector<std::size_t> okRows(const Table& t) {
    std::vector<std::size_t> rows;
    const auto& status = t.text("status");
    for (std::size_t r = 0; r < status.size(); ++r)
        if (status[r] == "ok") rows.push_back(r);
    return rows;
}

ReportTable notOkTable(const Table& t) {
    ReportTable table{"not_ok", "Subjects without results", {"subject", "status", "error"}, {}, ""};
    for (std::size_t r = 0; r < t.rowCount(); ++r)
        if (t.text("status")[r] != "ok")
            table.rows.push_back({t.text("subject")[r], t.text("status")[r], t.text("error")[r]});
    return table;
}

/// reliable = 0 anywhere, or any issues or implausible text, with those texts as the reasons.
ReportTable flaggedTable(const Table& t, const std::vector<std::size_t>& ok) {
    ReportTable table{"flagged", "Subjects with flagged results", {"subject", "reasons"}, {}, ""};
    for (std::size_t r : ok) {
        std::string reasons;
        for (const TableColumn& c : t.columns()) {
            const std::string& n = c.name;
            if (!c.isText && (n == "reliable" || endsWith(n, ".reliable")) && c.numbers[r] == 0)
                reasons += (reasons.empty() ? "" : "; ") + n + " = 0";
            if (c.isText &&
                (n == "issues" || n == "implausible" || endsWith(n, ".issues") || endsWith(n, ".implausible")) &&
                !c.texts[r].empty())
                reasons += (reasons.empty() ? "" : "; ") + n + ": " + c.texts[r];
        }
        if (!reasons.empty()) table.rows.push_back({t.text("subject")[r], reasons});
    }
    table.note = fmt::format("{} of {} subjects with results are flagged.", table.rows.size(), ok.size());
    return table;
}

/// Finite values of column `c` over `rows`, with the paired values of `ref` when given.
stats::Sample finite(const TableColumn& c, const std::vector<std::size_t>& rows, const TableColumn* ref = nullptr,
                     stats::Sample* paired = nullptr) {
    std::vector<double> x, y;
    for (std::size_t r : rows)
        if (std::isfinite(c.numbers[r]) && (!ref || std::isfinite(ref->numbers[r])))
            x.push_back(c.numbers[r]), y.push_back(ref ? ref->numbers[r] : 0.0);
    if (paired) *paired = Eigen::Map<stats::Sample>(y.data(), Eigen::Index(y.size()));
    return Eigen::Map<stats::Sample>(x.data(), Eigen::Index(x.size()));
}

} // namespace

void writeCohortReport(const Table& t, const std::vector<std::string>& carried, const std::string& title,
                       const std::filesystem::path& file) {
    const std::set<std::string> references(carried.begin(), carried.end());
    const std::vector<std::size_t> ok = okRows(t);
    stats::Report report("Cohort: " + title);
    report.addParagraph(
        fmt::format("{} subjects: {} with results, {} without.", t.rowCount(), ok.size(), t.rowCount() - ok.size()));
    if (ok.size() < t.rowCount()) report.addTable(notOkTable(t));
    report.addTable(flaggedTable(t, ok));
    std::vector<const TableColumn*> measures, refs;
    for (const TableColumn& c : t.columns()) {
        if (c.isText || c.name == "reliable" || endsWith(c.name, ".reliable")) continue;
        (references.count(c.name) || c.name == "bmi" ? refs : measures).push_back(&c);
    }
    std::vector<std::string> names;
    std::vector<stats::Descriptives> rows;
    for (const TableColumn* c : measures) {
        stats::Sample x = finite(*c, ok);
        if (x.size() < 3 || !x.allFinite()) continue; // describe needs three values
        names.push_back(label(*c)), rows.push_back(stats::describe(x));
    }
    ReportTable d = stats::descriptivesTable("distributions", names, rows, 4);
    d.title = "Distribution of each measurement (subjects with results)";
    d.note = "Measurements with fewer than 3 values are left out.";
    report.addTable(std::move(d));
    ReportTable corr{
        "correlations", "Pearson's r with the manifest's columns", {"measurement", "reference", "n", "r", "p"}, {}, ""};
    const TableColumn* bmi = t.find("bmi");
    for (const TableColumn* ref : refs)
        for (const TableColumn* c : measures) {
            stats::Sample y, x = finite(*c, ok, ref, &y);
            try {
                stats::Correlation r = stats::pearson(x, y);
                corr.rows.push_back({label(*c), label(*ref), std::to_string(r.n), stats::formatNumber(r.r, 4),
                                     stats::formatNumber(r.p, 4)});
                if (ref == bmi &&
                    (c->name.find("circumference") != std::string::npos || c->name.find("volume") != std::string::npos))
                    report.addScatter({"bmi_" + c->name, c->name + " against BMI", label(*ref), label(*c), y, x});
            } catch (const stats::StatsError&) { // fewer than 3 pairs, or a constant column: no r
            }
        }
    corr.note = refs.empty() ? "The manifest carried no numeric column (weight, stature, ...)."
                             : "Pairs where both values are present; n < 3 or a constant column gives no r.";
    report.addTable(std::move(corr));
    report.writeHtml(file.string());
}

} // namespace soma::nodes::cohort
