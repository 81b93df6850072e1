#include "nodes/cohort/cohort_table.h"

#include "graph/value.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <utility>

namespace soma::nodes::cohort {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// One measurement column of the cohort table, gathered over the subjects.
struct MergedColumn {
    std::string name, unit;
    bool isText = false;
    std::vector<std::string> texts; ///< a cell a subject, as text ("" missing)
    std::vector<double> numbers;    ///< NaN missing
};

/// The one-row tables of `outputs` that one subject's run wrote, in the order of `outputs`.
std::vector<std::pair<std::string, Table>> oneRowTables(const SubjectStatus& s, const std::vector<std::string>& outputs,
                                                        bool strict) {
    std::vector<std::pair<std::string, Table>> tables;
    if (s.status != "ok") return tables;
    const fs::path record = s.results / "run.json";
    std::ifstream in(record);
    json j = json::parse(in, nullptr, false);
    if (!j.is_object() || !j["outputs"].is_object())
        throw CohortError(fmt::format("{}: not a run record (subject {})", record.string(), s.subject));
    for (const std::string& output : outputs) {
        const std::string file = output + ".csv"; // how a Table is saved (table_value.h)
        if (!j["outputs"].contains(file)) {
            if (strict) throw CohortError(fmt::format("subject {}: its run wrote no {}", s.subject, file));
            continue;
        }
        Table t;
        try {
            t = readTableCsv(s.results / file);
        } catch (const graph::ValueLoadError& e) {
            throw CohortError(fmt::format("subject {}: {}", s.subject, e.what()));
        }
        if (t.rowCount() == 1)
            tables.emplace_back(output, std::move(t));
        else if (strict)
            throw CohortError(fmt::format("subject {}: {} has {} rows; only one-row tables merge into the cohort table",
                                          s.subject, (s.results / file).string(), t.rowCount()));
    }
    return tables;
}

void addColumn(Table& t, const TableColumn& c) {
    if (c.isText)
        t.addText(c.name, c.texts, c.unit);
    else
        t.addNumbers(c.name, c.unit, c.numbers);
}

/// Subject, status and error columns, the carried ones and BMI.
Table subjectColumns(const Manifest& m, const std::vector<SubjectStatus>& statuses) {
    std::vector<std::string> ids, status, error;
    for (const SubjectStatus& s : statuses)
        ids.push_back(s.subject), status.push_back(s.status), error.push_back(s.error);
    Table t;
    t.addText("subject", ids).addText("status", status).addText("error", error);
    for (const TableColumn& c : m.carried.columns()) addColumn(t, c);
    if (m.carried.has("weight") && m.carried.has("stature")) {
        std::vector<double> bmi;
        for (const ManifestRow& r : m.rows)
            bmi.push_back(r.weightKg > 0 && r.statureM > 0 ? r.weightKg / (r.statureM * r.statureM) : NAN);
        t.addNumbers(m.carried.has("bmi") ? "bmi_from_manifest" : "bmi", "kg/m^2", std::move(bmi));
    }
    return t;
}

} // namespace

std::string iso7250Name(const std::string& id) {
    // ISO 7250-1:2017's names for the measurements we take; the others keep ours.
    static const std::map<std::string, std::string> names = {
        {"stature", "stature"},
        {"head_girth", "head_circumference"},
        {"neck_girth", "neck_circumference"},
        {"chest_girth", "chest_circumference"},
        {"waist_girth", "waist_circumference"},
        {"hip_girth", "hip_circumference"},
        {"arm_girth_relaxed", "upper_arm_circumference"},
        {"forearm_girth", "forearm_circumference"},
        {"wrist_girth", "wrist_circumference"},
        {"calf_girth", "calf_circumference"},
    };
    auto it = names.find(id);
    return it == names.end() ? id : it->second;
}

Table mergeCohort(const Manifest& m, const fs::path& out, const std::vector<std::string>& outputs, bool strict) {
    std::vector<SubjectStatus> statuses;
    for (const ManifestRow& r : m.rows) statuses.push_back(readSubjectStatus(out, r.subject));
    Table t = subjectColumns(m, statuses);
    std::set<std::string> used;
    for (const TableColumn& c : t.columns()) used.insert(c.name);
    std::map<std::pair<std::string, std::string>, std::size_t> index; // (output, column) -> merged column
    std::vector<MergedColumn> merged;
    const std::size_t n = m.rows.size();
    for (std::size_t row = 0; row < n; ++row) {
        for (const auto& [output, table] : oneRowTables(statuses[row], outputs, strict)) {
            for (const TableColumn& c : table.columns()) {
                if (c.name == "subject") continue; // the cohort table's own first column
                auto [it, fresh] = index.emplace(std::make_pair(output, c.name), merged.size());
                if (fresh) {
                    std::string name = iso7250Name(c.name);
                    if (!used.insert(name).second) used.insert(name = output + "." + c.name);
                    merged.push_back(
                        {name, c.unit, c.isText, std::vector<std::string>(n), std::vector<double>(n, NAN)});
                }
                MergedColumn& mc = merged[it->second];
                if (mc.unit != c.unit)
                    throw CohortError(fmt::format("subject {}: {}.{} is in [{}], an earlier subject's in [{}]",
                                                  m.rows[row].subject, output, c.name, c.unit, mc.unit));
                mc.isText = mc.isText || c.isText;
                mc.texts[row] = c.isText || !std::isnan(c.numbers[0]) ? c.cellText(0) : "";
                if (!c.isText) mc.numbers[row] = c.numbers[0];
            }
        }
    }
    for (MergedColumn& c : merged) {
        if (c.isText)
            t.addText(c.name, std::move(c.texts), c.unit);
        else
            t.addNumbers(c.name, c.unit, std::move(c.numbers));
    }
    return t;
}

} // namespace soma::nodes::cohort
