#include "nodes/values/points_value.h"

#include "nodes/values/table_value.h" // formatExact: numbers that read back bit for bit

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace soma::nodes {

namespace fs = std::filesystem;

namespace {

bool usableName(const std::string& s, bool allowEmpty) {
    if (s.empty()) return allowEmpty;
    return std::none_of(s.begin(), s.end(),
                        [](char c) { return c == ',' || c == '"' || std::isspace(static_cast<unsigned char>(c)); });
}

// Point i's x, y, z and column values in shortest exact form, `separator` between them.
void writeNumbers(std::ostream& out, const SalientPoints& points, std::size_t i, char separator) {
    out << formatExact(points.positions[i][0]) << separator << formatExact(points.positions[i][1]) << separator
        << formatExact(points.positions[i][2]);
    for (const auto& column : points.columns) out << separator << formatExact(column[i]);
}

} // namespace

void SalientPoints::addColumn(const std::string& name, std::vector<double> values) {
    if (!usableName(name, false))
        throw std::invalid_argument("column name '" + name + "' is empty or has whitespace or commas");
    if (column(name)) throw std::invalid_argument("duplicate column '" + name + "'");
    if (values.size() != positions.size())
        throw std::invalid_argument(
            fmt::format("column '{}' has {} values for {} points", name, values.size(), positions.size()));
    columnNames.push_back(name);
    columns.push_back(std::move(values));
}

const std::vector<double>* SalientPoints::column(const std::string& name) const {
    for (std::size_t c = 0; c < columnNames.size(); ++c)
        if (columnNames[c] == name) return &columns[c];
    return nullptr;
}

void SalientPoints::validate() const {
    if (columnNames.size() != columns.size()) throw std::invalid_argument("column names and columns differ in count");
    std::set<std::string> seen;
    for (std::size_t c = 0; c < columns.size(); ++c) {
        if (!usableName(columnNames[c], false) || !seen.insert(columnNames[c]).second || columnNames[c] == "label")
            throw std::invalid_argument("bad or duplicate column name '" + columnNames[c] + "'");
        if (columns[c].size() != positions.size())
            throw std::invalid_argument("column '" + columnNames[c] + "' has the wrong length");
    }
    if (!labels.empty() && labels.size() != positions.size())
        throw std::invalid_argument("labels must be absent or one per point");
    for (const std::string& l : labels)
        if (!usableName(l, true)) throw std::invalid_argument("label '" + l + "' has whitespace or commas");
}

void writePointsCsv(const fs::path& file, const SalientPoints& points) {
    points.validate();
    std::ofstream out(file, std::ios::binary);
    out << "x [m],y [m],z [m]";
    for (const std::string& name : points.columnNames) out << ',' << name;
    if (!points.labels.empty()) out << ",label";
    out << '\n';
    for (std::size_t i = 0; i < points.size(); ++i) {
        writeNumbers(out, points, i, ',');
        if (!points.labels.empty()) out << ',' << points.labels[i];
        out << '\n';
    }
    if (!out) throw std::runtime_error("cannot write " + file.string());
}

void writePointsPly(const fs::path& file, const SalientPoints& points) {
    points.validate();
    // Labels become indices into a list kept in comments: PLY has no string properties.
    std::map<std::string, int> labelIndex;
    std::vector<std::string> labelNames;
    for (const std::string& l : points.labels)
        if (!l.empty() && labelIndex.emplace(l, static_cast<int>(labelNames.size())).second) labelNames.push_back(l);
    std::ofstream out(file, std::ios::binary);
    out << "ply\nformat ascii 1.0\ncomment somagraph Points (units m)\n";
    for (std::size_t k = 0; k < labelNames.size(); ++k) out << "comment label " << k << ' ' << labelNames[k] << '\n';
    out << "element vertex " << points.size() << "\nproperty double x\nproperty double y\nproperty double z\n";
    for (const std::string& name : points.columnNames) out << "property double " << name << '\n';
    if (!points.labels.empty()) out << "property int label\n";
    out << "end_header\n";
    for (std::size_t i = 0; i < points.size(); ++i) {
        writeNumbers(out, points, i, ' ');
        if (!points.labels.empty()) out << ' ' << (points.labels[i].empty() ? -1 : labelIndex.at(points.labels[i]));
        out << '\n';
    }
    if (!out) throw std::runtime_error("cannot write " + file.string());
}

SalientPoints readPointsCsv(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw graph::ValueLoadError("cannot read " + file.string());
    auto split = [](std::string line) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::vector<std::string> f;
        std::stringstream fields(line);
        for (std::string cell; std::getline(fields, cell, ',');) f.push_back(cell);
        if (!line.empty() && line.back() == ',') f.emplace_back();
        return f;
    };
    std::string line;
    if (!std::getline(in, line)) throw graph::ValueLoadError(file.string() + ":1: empty file");
    std::vector<std::string> header = split(line);
    if (header.size() < 3 || header[0] != "x [m]" || header[1] != "y [m]" || header[2] != "z [m]")
        throw graph::ValueLoadError(file.string() + ":1: expected the header 'x [m],y [m],z [m],...'");
    SalientPoints points;
    const bool hasLabels = header.back() == "label";
    points.columnNames.assign(header.begin() + 3, header.end() - (hasLabels ? 1 : 0));
    points.columns.resize(points.columnNames.size());
    std::size_t lineNo = 1;
    while (std::getline(in, line)) {
        ++lineNo;
        if (line.empty() || line == "\r") continue;
        std::vector<std::string> f = split(line);
        auto fail = [&](const std::string& what) {
            return graph::ValueLoadError(fmt::format("{}:{}: {}", file.string(), lineNo, what));
        };
        if (f.size() != header.size()) throw fail(fmt::format("expected {} fields, found {}", header.size(), f.size()));
        auto number = [&](const std::string& s) {
            double v = 0.0;
            auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
            if (ec != std::errc() || ptr != s.data() + s.size()) throw fail("'" + s + "' is not a number");
            return v;
        };
        points.positions.push_back({number(f[0]), number(f[1]), number(f[2])});
        for (std::size_t c = 0; c < points.columns.size(); ++c) points.columns[c].push_back(number(f[3 + c]));
        if (hasLabels) points.labels.push_back(f.back());
    }
    try {
        points.validate();
    } catch (const std::invalid_argument& e) {
        throw graph::ValueLoadError(file.string() + ": " + e.what());
    }
    return points;
}

PointsValue::PointsValue(SalientPoints points) : points_(std::move(points)) { points_.validate(); }

graph::Hash128 PointsValue::contentHash() const {
    graph::Hasher h;
    h.field(static_cast<std::uint64_t>(points_.size()))
        .bytes(points_.positions.data(), points_.positions.size() * sizeof(points_.positions[0]));
    h.field(static_cast<std::uint64_t>(points_.columns.size()));
    for (std::size_t c = 0; c < points_.columns.size(); ++c)
        h.field(points_.columnNames[c]).bytes(points_.columns[c].data(), points_.columns[c].size() * sizeof(double));
    h.field(static_cast<std::uint64_t>(points_.labels.size()));
    for (const std::string& l : points_.labels) h.field(l);
    return h.digest();
}

std::size_t PointsValue::byteSize() const {
    std::size_t bytes = sizeof(*this) + points_.positions.size() * sizeof(points_.positions[0]);
    for (const auto& c : points_.columns) bytes += c.size() * sizeof(double);
    for (const std::string& l : points_.labels) bytes += sizeof(l) + l.size();
    return bytes;
}

std::string PointsValue::summary() const {
    std::string cols;
    for (const std::string& n : points_.columnNames) cols += (cols.empty() ? "" : ", ") + n;
    return fmt::format("{} points ({}){}", points_.size(), cols, points_.labels.empty() ? "" : ", labelled");
}

graph::ValueType pointsValueType() {
    return graph::filesValueType<PointsValue>(
        "salient points (m) with descriptor columns and optional labels; PLY vertices + CSV",
        {{".ply", [](const PointsValue& value, const fs::path& file) { writePointsPly(file, value.points()); }},
         {".csv", [](const PointsValue& value, const fs::path& file) { writePointsCsv(file, value.points()); }}},
        ".csv", [](const fs::path& file) { return std::make_shared<PointsValue>(readPointsCsv(file)); });
}

} // namespace soma::nodes
