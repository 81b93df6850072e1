#include "nodes/values/landmarks_value.h"

#include "nodes/values/table_value.h" // formatExact: numbers that read back bit for bit

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace soma::nodes {

namespace fs = std::filesystem;

const char* landmarkSourceName(LandmarkSource source) {
    switch (source) {
    case LandmarkSource::Marker: return "marker";
    case LandmarkSource::Automatic: return "automatic";
    case LandmarkSource::Manual: return "manual";
    case LandmarkSource::Truth: return "truth";
    case LandmarkSource::Fitted: return "fitted";
    }
    return "automatic";
}

LandmarkSource parseLandmarkSource(const std::string& name) {
    for (LandmarkSource s : {LandmarkSource::Marker, LandmarkSource::Automatic, LandmarkSource::Manual,
                             LandmarkSource::Truth, LandmarkSource::Fitted})
        if (name == landmarkSourceName(s)) return s;
    throw std::invalid_argument("unknown landmark source '" + name +
                                "' (expected marker, automatic, manual, truth or fitted)");
}

const NamedPoint* LandmarksValue::find(const std::string& name) const {
    for (const NamedPoint& p : points_)
        if (p.name == name) return &p;
    return nullptr;
}

graph::Hash128 LandmarksValue::contentHash() const {
    graph::Hasher h;
    h.field(static_cast<std::uint64_t>(points_.size()));
    for (const NamedPoint& p : points_)
        h.field(p.name).bytes(p.position.data(), sizeof(p.position)).field(std::string(landmarkSourceName(p.source)));
    return h.digest();
}

std::size_t LandmarksValue::byteSize() const {
    std::size_t bytes = sizeof(*this);
    for (const NamedPoint& p : points_) bytes += sizeof(p) + p.name.size();
    return bytes;
}

std::string LandmarksValue::summary() const { return fmt::format("{} landmarks", points_.size()); }

std::string landmarksCsv(const std::vector<NamedPoint>& points) {
    std::string s = "name,x [m],y [m],z [m],source\n";
    for (const NamedPoint& p : points)
        s += p.name + ',' + formatExact(p.position[0]) + ',' + formatExact(p.position[1]) + ',' +
             formatExact(p.position[2]) + ',' + landmarkSourceName(p.source) + '\n';
    return s;
}

void writeLandmarksCsv(const fs::path& file, const std::vector<NamedPoint>& points) {
    std::ofstream out(file, std::ios::binary);
    out << landmarksCsv(points);
    if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::string landmarksJson(const std::vector<NamedPoint>& points) {
    nlohmann::json list = nlohmann::json::array();
    for (const NamedPoint& p : points)
        list.push_back({{"name", p.name}, {"position", p.position}, {"source", landmarkSourceName(p.source)}});
    return nlohmann::json{{"units", "m"}, {"landmarks", list}}.dump(2) + "\n";
}

std::vector<NamedPoint> readLandmarksCsv(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw graph::ValueLoadError("cannot read " + file.string());
    std::string line;
    std::size_t lineNo = 1;
    if (!std::getline(in, line) || line.rfind("name,x", 0) != 0)
        throw graph::ValueLoadError(file.string() + ":1: expected the header 'name,x [m],y [m],z [m],source'");
    std::vector<NamedPoint> points;
    while (std::getline(in, line)) {
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        std::vector<std::string> f;
        std::stringstream fields(line);
        for (std::string cell; std::getline(fields, cell, ',');) f.push_back(cell);
        auto fail = [&](const std::string& what) {
            return graph::ValueLoadError(fmt::format("{}:{}: {}", file.string(), lineNo, what));
        };
        if (f.size() != 5) throw fail(fmt::format("expected 5 fields, found {}", f.size()));
        NamedPoint p;
        p.name = f[0];
        for (int i = 0; i < 3; ++i) {
            const std::string& s = f[1 + i];
            auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), p.position[i]);
            if (ec != std::errc() || ptr != s.data() + s.size()) throw fail("coordinate '" + s + "' is not a number");
        }
        try {
            p.source = parseLandmarkSource(f[4]);
        } catch (const std::invalid_argument& e) {
            throw fail(e.what());
        }
        points.push_back(std::move(p));
    }
    return points;
}

graph::ValueType landmarksValueType() {
    return graph::filesValueType<LandmarksValue>(
        "named 3D points (m) with their source (marker, automatic, manual, truth); CSV + JSON",
        {{".csv", [](const LandmarksValue& value, const fs::path& file) { writeLandmarksCsv(file, value.points()); }},
         {".json",
          [](const LandmarksValue& value, const fs::path& file) {
        std::ofstream(file, std::ios::binary) << landmarksJson(value.points());
          }}},
        ".csv", [](const fs::path& file) { return std::make_shared<LandmarksValue>(readLandmarksCsv(file)); });
}

} // namespace soma::nodes
