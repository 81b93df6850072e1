#include "nodes/cohort/manifest.h"

#include "graph/value.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace soma::nodes::cohort {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kUnits = {"auto", "mm", "cm", "dm", "m"};
const std::vector<std::string> kUpAxes = {"auto", "x", "y", "z", "-x", "-y", "-z"};
/// Columns the manifest reader interprets; every other one is carried as it is.
const std::set<std::string> kKnown = {"subject", "file", "units", "up", "sex", "weight", "stature", "landmarks"};

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

/// A cell as text ("" when missing), whether the column was read as numbers or text.
std::string cell(const TableColumn& c, std::size_t row) {
    if (c.isText) return c.texts[row];
    return std::isnan(c.numbers[row]) ? std::string() : c.cellText(row);
}

/// A number cell of a numeric column (NaN when missing); a text column is an error at `where`.
double number(const TableColumn& c, std::size_t row, const std::string& where) {
    if (!c.isText) return c.numbers[row];
    const std::string& t = c.texts[row];
    if (t.empty()) return NAN;
    throw CohortError(fmt::format("{}: {} '{}' is not a number", where, c.name, t));
}

/// Metres per unit of a stature column ("" reads as metres, which the range check then guards).
double metresPer(const TableColumn& stature, const std::string& manifest) {
    static const std::map<std::string, double> perUnit = {{"", 1.0}, {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}};
    auto it = perUnit.find(stature.unit);
    if (it == perUnit.end())
        throw CohortError(fmt::format("{}:1: stature unit '{}' is not m, cm or mm", manifest, stature.unit));
    return it->second;
}

fs::path existingFile(const std::string& text, const fs::path& base, const std::string& what,
                      const std::string& where) {
    if (text.empty()) throw CohortError(fmt::format("{}: {} is empty", where, what));
    fs::path p = fs::path(text).is_absolute() ? fs::path(text) : base / text;
    if (!fs::is_regular_file(p))
        throw CohortError(
            fmt::format("{}: {} '{}' does not exist ({})", where, what, text, p.lexically_normal().string()));
    return fs::absolute(p).lexically_normal();
}

std::string oneOf(const std::string& text, const std::vector<std::string>& allowed, const std::string& what,
                  const std::string& where) {
    if (text.empty()) return allowed.front();
    if (std::find(allowed.begin(), allowed.end(), text) == allowed.end())
        throw CohortError(fmt::format("{}: {} '{}' is not one of {}", where, what, text, joined(allowed)));
    return text;
}

std::string sexOf(std::string text, const std::string& where) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (text.empty()) return text;
    if (text == "m" || text == "male") return "m";
    if (text == "f" || text == "female") return "f";
    throw CohortError(fmt::format("{}: sex '{}' is not m or f", where, text));
}

double inRange(double value, double lo, double hi, const std::string& what, const std::string& where) {
    if (std::isnan(value)) return 0;
    if (!(value >= lo && value <= hi))
        throw CohortError(fmt::format("{}: {} {} is outside {}-{}", where, what, formatExact(value), lo, hi));
    return value;
}

ManifestRow readRow(const Table& t, std::size_t r, const fs::path& base, const std::string& where,
                    const std::string& manifest) {
    ManifestRow row;
    row.subject = cell(t.column("subject"), r);
    if (!isSafeSubjectId(row.subject))
        throw CohortError(fmt::format("{}: subject id '{}' must be 1-100 letters, digits, '.', '_' or '-' (not "
                                      "starting with '.')",
                                      where, row.subject));
    row.file = existingFile(cell(t.column("file"), r), base, "file", where);
    if (const TableColumn* c = t.find("units")) row.units = oneOf(cell(*c, r), kUnits, "units", where);
    if (const TableColumn* c = t.find("up")) row.up = oneOf(cell(*c, r), kUpAxes, "up", where);
    if (const TableColumn* c = t.find("sex")) row.sex = sexOf(cell(*c, r), where);
    if (const TableColumn* c = t.find("weight")) {
        if (!c->unit.empty() && c->unit != "kg")
            throw CohortError(fmt::format("{}:1: weight unit '{}' is not kg", manifest, c->unit));
        row.weightKg = inRange(number(*c, r, where), 2, 400, "weight [kg]", where);
    }
    if (const TableColumn* c = t.find("stature"))
        row.statureM = inRange(number(*c, r, where) * metresPer(*c, manifest), 0.4, 2.6, "stature [m]", where);
    if (const TableColumn* c = t.find("landmarks"); c && !cell(*c, r).empty())
        row.landmarks = existingFile(cell(*c, r), base, "landmarks", where);
    return row;
}

/// sex, weight [kg], stature [m] as read, then the manifest's own extra columns.
Table carriedColumns(const Table& t, const std::vector<ManifestRow>& rows) {
    Table out;
    auto values = [&](auto member) {
        std::vector<double> v;
        for (const ManifestRow& r : rows) v.push_back(r.*member > 0 ? r.*member : NAN);
        return v;
    };
    if (t.has("sex")) {
        std::vector<std::string> sex;
        for (const ManifestRow& r : rows) sex.push_back(r.sex);
        out.addText("sex", std::move(sex));
    }
    if (t.has("weight")) out.addNumbers("weight", "kg", values(&ManifestRow::weightKg));
    if (t.has("stature")) out.addNumbers("stature", "m", values(&ManifestRow::statureM));
    for (const TableColumn& c : t.columns()) {
        if (kKnown.count(c.name)) continue;
        if (c.isText)
            out.addText(c.name, c.texts, c.unit);
        else
            out.addNumbers(c.name, c.unit, c.numbers);
    }
    return out;
}

} // namespace

bool isSafeSubjectId(const std::string& id) {
    if (id.empty() || id.size() > 100 || id[0] == '.') return false;
    return std::all_of(id.begin(), id.end(),
                       [](unsigned char c) { return std::isalnum(c) || c == '.' || c == '_' || c == '-'; });
}

Manifest readManifest(const fs::path& file) {
    Manifest m;
    m.file = file;
    const std::string name = file.string();
    Table t;
    CsvSource source;
    try {
        t = readTableCsv(file, &source);
    } catch (const graph::ValueLoadError& e) {
        throw CohortError(e.what());
    }
    for (const char* required : {"subject", "file"})
        if (!t.has(required))
            throw CohortError(
                fmt::format("{}:1: no '{}' column (a manifest needs subject and file; it has {})", name, required, [&] {
                    std::vector<std::string> names;
                    for (const TableColumn& c : t.columns()) names.push_back(c.name);
                    return joined(names);
                }()));
    if (t.rowCount() == 0) throw CohortError(name + ":2: no subjects");
    const fs::path base = fs::absolute(file).parent_path();
    std::map<std::string, std::size_t> seen; // id -> line
    for (std::size_t r = 0; r < t.rowCount(); ++r) {
        const std::string where = source.where(r);
        ManifestRow row = readRow(t, r, base, where, name);
        row.line = r < source.rowLines.size() ? source.rowLines[r] : r + 2;
        if (auto [it, fresh] = seen.emplace(row.subject, row.line); !fresh)
            throw CohortError(fmt::format("{}: subject '{}' is already on line {}", where, row.subject, it->second));
        m.rows.push_back(std::move(row));
    }
    m.carried = carriedColumns(t, m.rows);
    return m;
}

} // namespace soma::nodes::cohort
