// soma serve's answers: scans, display meshes, Table 1 from placed landmarks, saved sessions.
#include "nodes/serve/serve_api.h"

#include "graph/atomic_file.h"
#include "graph/cache.h"
#include "graph/evaluator.h"
#include "graph/hash.h"
#include "graph/keys.h"
#include "graph/pipeline.h"
#include "io/mesh_scalars.h"
#include "nodes/landmarks/landmark_sets.h"
#include "nodes/measure/standard_measures.h"
#include "nodes/stats/stats_command.h"
#include "nodes/values/document_value.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/mesh_value.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace soma::nodes::serve {

namespace {

constexpr const char* kWork = ".soma-serve"; ///< the server's own folder inside the served one

struct Placed {
    std::array<double, 3> position{};               ///< metres
    LandmarkSource source = LandmarkSource::Manual; ///< where the rater's landmark came from
};
using Landmarks = std::map<std::string, Placed>;

std::map<std::string, const measure::Definition*> definitionsById() {
    std::map<std::string, const measure::Definition*> out;
    for (const auto* list : {&measure::table1Definitions(), &measure::surfaceLengthDefinitions()})
        for (const measure::Definition& d : *list) out[d.id] = &d;
    return out;
}

/// The landmark names a definition needs, in the order it names them.
std::vector<std::string> landmarksOf(const measure::Definition& d) {
    std::vector<std::string> names;
    auto add = [&](const std::string& n) {
        if (!n.empty() && std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    };
    for (const measure::PointSpec* p : {&d.at, &d.to}) add(p->a), add(p->b);
    add(d.line[0]), add(d.line[1]);
    for (const measure::PointSpec& p : d.via) add(p.a), add(p.b);
    return names;
}

std::string shapeOf(measure::Kind kind) {
    switch (kind) {
    case measure::Kind::Height: return "height";
    case measure::Kind::Distance: return "length";
    case measure::Kind::Breadth: return "breadth";
    case measure::Kind::SurfaceLength: return "path";
    default: return "girth"; // girths, and a section breadth's hull
    }
}

/// A request's landmarks: {"name": [x, y, z]} or {"name": {"position": [x, y, z], "source": s}} in
/// metres, s one of marker, automatic, manual, file (a file a person placed: manual); checked.
Landmarks parseLandmarks(const json& j) {
    if (!j.is_object()) throw ApiError(400, "'landmarks': expected an object {\"name\": [x, y, z]}");
    Landmarks out;
    for (const auto& [name, given] : j.items()) {
        LandmarkSource source = LandmarkSource::Manual;
        const json& v = given.is_object() && given.contains("position") ? given["position"] : given;
        if (given.is_object() && given.contains("source")) {
            const std::string s = given["source"].is_string() ? given["source"].get<std::string>() : "";
            try {
                if (s != "file") source = parseLandmarkSource(s); // "file": read from a file that said none
            } catch (const std::invalid_argument&) {
                throw ApiError(400, "landmark '" + name + "': source '" + s +
                                        "': marker, automatic, manual, truth, fitted or file");
            }
        }
        const bool goodName = !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
        });
        if (!goodName) throw ApiError(400, "landmark name '" + name + "': letters, digits and '_' only");
        if (!v.is_array() || v.size() != 3) throw ApiError(400, "landmark '" + name + "': expected [x, y, z]");
        std::array<double, 3> p{};
        for (int k = 0; k < 3; ++k) {
            if (!v[std::size_t(k)].is_number())
                throw ApiError(400, "landmark '" + name + "': coordinates must be numbers");
            p[std::size_t(k)] = v[std::size_t(k)].get<double>();
            if (!std::isfinite(p[std::size_t(k)]) || std::abs(p[std::size_t(k)]) > 10)
                throw ApiError(400, "landmark '" + name + "': coordinates in metres, within 10 m of the origin");
        }
        out[name] = {p, source};
    }
    return out;
}

/// A request's plane tilts, {"waist_girth": [front, side]} in degrees, as measure.standard's
/// `tilts` text ("waist_girth=5:0,...").
std::string parseTilts(const json& request, const std::map<std::string, const measure::Definition*>& definitions) {
    if (!request.contains("tilts")) return {};
    const json& j = request["tilts"];
    if (!j.is_object()) throw ApiError(400, "'tilts': expected an object {\"id\": [front, side]} in degrees");
    std::string text;
    for (const auto& [id, v] : j.items()) {
        const auto d = definitions.find(id);
        if (d == definitions.end()) throw ApiError(400, "'tilts': unknown measurement '" + id + "'");
        if (!measure::hasSectionPlane(d->second->kind))
            throw ApiError(400, "'tilts': '" + id + "' has no section plane to tilt");
        if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
            throw ApiError(400, "'tilts': '" + id + "': expected [front, side] in degrees");
        const double front = v[0].get<double>(), side = v[1].get<double>();
        if (!(std::abs(front) <= measure::PlaneTilt::kMaxDegrees && std::abs(side) <= measure::PlaneTilt::kMaxDegrees))
            throw ApiError(400, "'tilts': '" + id + "': at most 45 degrees either way");
        if (front != 0 || side != 0)
            text += fmt::format("{}{}={:.6g}:{:.6g}", text.empty() ? "" : ",", id, front, side);
    }
    return text;
}

std::string requireString(const json& j, const char* field) {
    if (!j.is_object() || !j.contains(field) || !j[field].is_string())
        throw ApiError(400, std::string("'") + field + "': expected a string");
    return j[field].get<std::string>();
}

std::string lndText(const std::vector<NamedPoint>& points) {
    std::string s = "Somagraph soma serve landmarks (CAESAR .lnd layout, millimetres)\nAUX =\n";
    int i = 1;
    for (const NamedPoint& p : points)
        s += fmt::format("{} 1 1 0 {:.4f} {:.4f} {:.4f} {}\n", i++, 1e3 * p.position[0], 1e3 * p.position[1],
                         1e3 * p.position[2], p.name);
    return s + "END =\n";
}

std::vector<NamedPoint> placed(const Landmarks& l) {
    std::vector<NamedPoint> out;
    for (const auto& [name, p] : l) out.push_back({name, p.position, p.source});
    return out;
}

void appendMeshArrays(std::string& out, const io::Mesh& mesh) {
    auto put = [&](const void* data, std::size_t bytes) { out.append(static_cast<const char*>(data), bytes); };
    const std::vector<float>* measured = io::vertexScalar(mesh, io::kMeasuredScalar);
    const std::uint32_t n = std::uint32_t(mesh.vertexCount()), m = std::uint32_t(mesh.triangles.size());
    const bool gray = mesh.gray.size() == n, labels = mesh.labels.size() == n, meas = measured && measured->size() == n;
    const std::uint32_t header[4] = {1, n, m,
                                     std::uint32_t(gray) | std::uint32_t(labels) << 1 | std::uint32_t(meas) << 2};
    put("SOMA", 4), put(header, sizeof header);
    put(mesh.positions.data(), sizeof(float) * 3 * n); // io::Vec3f: three packed floats
    put(mesh.triangles.data(), sizeof(std::uint32_t) * 3 * m);
    if (gray) put(mesh.gray.data(), sizeof(float) * n);
    if (labels) put(mesh.labels.data(), sizeof(std::int32_t) * n);
    if (meas) put(measured->data(), sizeof(float) * n);
}

} // namespace

struct ServeApi::Impl {
    ServeOptions options;
    const graph::Registries& registries;
    fs::path root, work;
    graph::DiskCache disk;
    graph::MemoryCache memory;
    graph::FileHashes files;
    std::map<std::string, const measure::Definition*> definitions = definitionsById();
    std::mutex mutex; // one evaluation at a time: the caches and the file hashes are shared

    Impl(ServeOptions o, const graph::Registries& r)
        : options(std::move(o)), registries(r), disk(options.cache), memory(options.memoryBytes),
          files(disk.root() / "files.json") {
        std::error_code ec;
        root = fs::canonical(options.folder, ec);
        if (ec || !fs::is_directory(root)) throw std::runtime_error(options.folder.string() + ": not a folder");
        work = root / kWork;
        fs::remove_all(work / "tmp"); // landmark files of an earlier server's requests
        fs::create_directories(work / "tmp");
        graph::loadPipeline(options.pipeline, registries.nodes); // fail now, not at the first request
    }

    fs::path scanFile(const std::string& id) const { return resolveInside(root, id); }

    /// The landmarks as a file named by its content: a changed set is a new path, so the file
    /// hashes (kept by path, size and time) never see a stale file.
    fs::path landmarkFile(const Landmarks& l) const {
        if (l.empty()) {
            fs::path none = work / "tmp" / "none.csv"; // hashed for the keys, never read
            if (!fs::exists(none)) graph::writeFileAtomically(none, "");
            return none;
        }
        const std::string text = landmarksCsv(placed(l));
        fs::path file = work / "tmp" / (graph::hashBytes(text.data(), text.size()).hex() + ".csv");
        if (!fs::exists(file)) graph::writeFileAtomically(file, text);
        return file;
    }

    /// Evaluates `targets` of the scan's pipeline; the pipeline's failure is a 422 naming the node.
    graph::RunResult run(const fs::path& scan, const Landmarks& l, const std::vector<std::string>& targets,
                         const std::string& measurements = "", const std::string& tilts = "") {
        std::vector<graph::Override> overrides = {
            {"scan", scan.string()}, {"landmarks", landmarkFile(l).string()}, {"landmark_units", "m"}};
        if (!measurements.empty()) overrides.push_back({"measurements", measurements});
        if (!tilts.empty()) overrides.push_back({"tilts", tilts});
        std::lock_guard<std::mutex> lock(mutex);
        graph::Pipeline pipeline = graph::loadPipeline(options.pipeline, registries.nodes, overrides);
        graph::Evaluator evaluator(pipeline, registries.values, &disk, &memory, files);
        graph::RunOptions run;
        run.jobs = options.jobs;
        for (const std::string& t : targets) {
            graph::PortRef ref;
            ref.node = t.substr(0, t.find('.')), ref.port = t.substr(t.find('.') + 1);
            run.targets.push_back(ref);
        }
        graph::RunResult r = evaluator.run(run);
        if (!r.ok) throw ApiError(422, r.error);
        return r;
    }

    template <class T>
    std::shared_ptr<const T> value(const graph::RunResult& r, const std::string& target) {
        auto v = std::dynamic_pointer_cast<const T>(r.values.at(target));
        if (!v) throw std::logic_error(target + ": unexpected value type");
        return v;
    }

    json entry(const measure::Definition& d, const json* measured) const {
        json e = {{"id", d.id},
                  {"table1", d.table1},
                  {"group", d.group},
                  {"unit", "mm"},
                  {"landmarks", landmarksOf(d)},
                  {"shape", shapeOf(d.kind)},
                  {"allowable_error", 1e3 * d.allowableError}};
        if (!measured) {
            e.update(json{{"value", nullptr},
                          {"status", "missing: no landmarks placed"},
                          {"qc", "missing"},
                          {"points", json::array()}});
            return e;
        }
        const json& m = *measured;
        e["value"] = m.contains("value_mm") ? m["value_mm"] : json();
        e["status"] = m.value("status", "");
        e["qc"] = m.value("qc", "");
        e["points"] = m.contains("points_m") ? m["points_m"] : json::array();
        return e;
    }

    json measureWith(const fs::path& scan, const Landmarks& l, const std::vector<std::string>& ids,
                     const std::string& tilts = "") {
        json list = json::array();
        if (l.empty()) {
            for (const std::string& id : ids) list.push_back(entry(*definitions.at(id), nullptr));
            return list;
        }
        std::string joined;
        for (const std::string& id : ids) joined += (joined.empty() ? "" : ",") + id;
        graph::RunResult r = run(scan, l, {"measured.geometry"}, joined, tilts);
        const json geometry = json::parse(value<DocumentValue>(r, "measured.geometry")->text());
        for (const std::string& id : ids)
            list.push_back(entry(*definitions.at(id), geometry.contains(id) ? &geometry[id] : nullptr));
        return list;
    }

    std::vector<std::string> table1Ids() const {
        std::vector<std::string> ids;
        for (const measure::Definition& d : measure::table1Definitions()) ids.push_back(d.id);
        return ids;
    }

    std::vector<std::string> requestedIds(const json& request) const {
        if (!request.contains("measurements")) return table1Ids();
        const json& m = request["measurements"];
        if (!m.is_array() || m.empty()) throw ApiError(400, "'measurements': expected a non-empty list of ids");
        std::vector<std::string> ids;
        for (const json& id : m) {
            if (!id.is_string() || !definitions.count(id.get<std::string>()))
                throw ApiError(400, "'measurements': unknown id " + id.dump());
            ids.push_back(id.get<std::string>());
        }
        return ids;
    }

    fs::path sessionFile(const std::string& scan, const std::string& rater, long trial, const char* ext) const {
        return work / "sessions" / sessionName(scan) / fmt::format("{}-{}{}", rater, trial, ext);
    }

    /// A landmark file beside the scan, as scanner software or `soma scan` leaves one.
    std::optional<fs::path> besideScan(const fs::path& scan) const {
        const fs::path dir = scan.parent_path(), stem = scan.stem();
        for (const fs::path& p :
             {dir / (stem.string() + ".lnd"), dir / (stem.string() + ".landmarks.csv"), dir / "landmarks.csv"}) {
            std::error_code ec;
            const fs::path real = fs::weakly_canonical(p, ec);
            if (!ec && fs::is_regular_file(real) && real.string().rfind(root.string() + "/", 0) == 0) return real;
        }
        return std::nullopt;
    }
};

ServeApi::ServeApi(ServeOptions options, const graph::Registries& registries)
    : impl_(std::make_unique<Impl>(std::move(options), registries)) {}
ServeApi::~ServeApi() = default;

json ServeApi::scans() const {
    json list = json::array();
    for (const ScanEntry& s : listScans(impl_->root)) list.push_back({{"id", s.id}, {"bytes", s.bytes}});
    return {{"folder", impl_->root.filename().string()}, {"scans", list}};
}

std::string ServeApi::meshBytes(const std::string& scan, const std::string& kind) {
    if (kind != "scan" && kind != "body") throw ApiError(400, "kind '" + kind + "': expected scan or body");
    const std::string target = kind == "scan" ? "scan.mesh" : "body.segments";
    graph::RunResult r = impl_->run(impl_->scanFile(scan), {}, {target});
    std::string out;
    appendMeshArrays(out, impl_->value<MeshValue>(r, target)->mesh());
    return out;
}

json ServeApi::state(const std::string& scan, const std::string& rater, long trial) {
    const fs::path file = impl_->scanFile(scan);
    if (!rater.empty()) checkRater(rater), checkTrial(trial);
    Landmarks l;
    json sources = json::object();
    // A landmark file's points, each with the source its `source` column gives (a session saved
    // here has one), else "file".
    auto take = [&](const fs::path& path, const std::string& unit) {
        const landmarks::LandmarkFile f = landmarks::readLandmarkFile(path.string(), unit);
        for (std::size_t i = 0; i < f.points.size(); ++i) {
            const std::optional<LandmarkSource> given = f.sources[i];
            l[f.points[i].name] = {f.points[i].position, given.value_or(LandmarkSource::Manual)};
            sources[f.points[i].name] = given ? landmarkSourceName(*given) : "file";
        }
    };
    const fs::path session = impl_->sessionFile(scan, rater, trial, ".csv");
    json tiltsSaved = json::object();
    if (!rater.empty() && fs::exists(session)) {
        take(session, "m");
        std::ifstream in(fs::path(session).replace_extension(".json"));
        const json saved = json::parse(in, nullptr, false);
        if (saved.is_object() && saved.contains("tilts")) tiltsSaved = saved["tilts"];
    } else if (std::optional<fs::path> beside = impl_->besideScan(file)) {
        try {
            take(*beside, "mm");
        } catch (const std::exception& e) {
            throw ApiError(422, e.what()); // names the file and line
        }
    } else {
        graph::RunResult r = impl_->run(file, {}, {"body.landmarks"});
        for (const NamedPoint& p : impl_->value<LandmarksValue>(r, "body.landmarks")->points()) {
            const std::string name = p.name == "head_top" ? "vertex" : p.name;
            if (name == "vertex" || name == "crotch" || name == "axilla_l" || name == "axilla_r")
                l[name] = {p.position, LandmarkSource::Automatic}, sources[name] = "automatic";
        }
    }
    json markers = json::array();
    try {
        graph::RunResult r = impl_->run(file, {}, {"markers.markers"});
        for (const NamedPoint& p : impl_->value<LandmarksValue>(r, "markers.markers")->points())
            if (p.name.find("_merged") == std::string::npos) markers.push_back(p.position);
    } catch (const ApiError&) {
        // no gray levels, or no dark dots: no suggestions
    }
    json landmarks = json::object();
    for (const auto& [name, p] : l) landmarks[name] = {{"position", p.position}, {"source", sources[name]}};
    return {{"scan", scan},
            {"measurements",
             impl_->measureWith(file, l, impl_->table1Ids(), parseTilts({{"tilts", tiltsSaved}}, impl_->definitions))},
            {"landmarks", landmarks},
            {"tilts", tiltsSaved},
            {"markers", markers}};
}

json ServeApi::measure(const json& request) {
    const std::string scan = requireString(request, "scan");
    const fs::path file = impl_->scanFile(scan);
    if (!request.contains("landmarks")) throw ApiError(400, "'landmarks': missing");
    const Landmarks l = parseLandmarks(request["landmarks"]);
    const std::vector<std::string> ids = impl_->requestedIds(request);
    const std::string tilts = parseTilts(request, impl_->definitions);
    const auto start = std::chrono::steady_clock::now();
    json list = impl_->measureWith(file, l, ids, tilts);
    return {{"measurements", list},
            {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
}

json ServeApi::save(const json& request) {
    const std::string scan = requireString(request, "scan"), rater = requireString(request, "rater");
    const fs::path file = impl_->scanFile(scan);
    checkRater(rater);
    if (!request.contains("trial") || !request["trial"].is_number_integer())
        throw ApiError(400, "'trial': expected a whole number");
    const long trial = request["trial"].get<long>();
    checkTrial(trial);
    if (scan.find_first_of(",\"\n\r") != std::string::npos)
        throw ApiError(400, "scan '" + scan + "': a comma or quote in its name does not fit the long table");
    if (!request.contains("landmarks")) throw ApiError(400, "'landmarks': missing");
    const Landmarks l = parseLandmarks(request["landmarks"]);
    if (l.empty()) throw ApiError(400, "'landmarks': nothing to save");
    const std::string tilts = parseTilts(request, impl_->definitions);
    // Measure first: a failure writes nothing.
    const json values = impl_->measureWith(file, l, impl_->table1Ids(), tilts);
    const std::vector<NamedPoint> points = placed(l);
    json session = json::parse(landmarksJson(points));
    session["tilts"] = request.value("tilts", json::object());
    std::vector<std::string> written;
    for (const auto& [ext, text] : std::vector<std::pair<const char*, std::string>>{
             {".csv", landmarksCsv(points)}, {".json", session.dump(2) + "\n"}, {".lnd", lndText(points)}}) {
        const fs::path p = impl_->sessionFile(scan, rater, trial, ext);
        fs::create_directories(p.parent_path());
        graph::writeFileAtomically(p, text);
        written.push_back(fs::relative(p, impl_->root).generic_string());
    }
    // The long table: this scan, rater and trial's rows replaced.
    const fs::path table = impl_->work / "measurements_long.csv";
    const std::string mine = fmt::format("\"{}\",", scan), tag = fmt::format(",\"{}\",{},", rater, trial);
    std::string text = "subject,measurement,rater,trial,value\n";
    if (std::ifstream in(table); in) {
        std::string line;
        std::getline(in, line); // header
        while (std::getline(in, line))
            if (!line.empty() && !(line.rfind(mine, 0) == 0 && line.find(tag) != std::string::npos))
                text += line + "\n";
    }
    for (const json& m : values)
        text += fmt::format("\"{}\",\"{}\",\"{}\",{},{}\n", scan, m["id"].get<std::string>(), rater, trial,
                            m["value"].is_number() ? fmt::format("{:.4f}", m["value"].get<double>()) : "");
    graph::writeFileAtomically(table, text);
    return {{"files", written},
            {"rows", values.size()},
            {"table", fs::relative(table, impl_->root).generic_string()},
            {"tilts", tilts}}; // measure_file.yaml's `tilts` for the same values
}

json ServeApi::reliability() {
    const fs::path table = impl_->work / "measurements_long.csv", out = impl_->work / "reliability";
    if (!fs::exists(table)) throw ApiError(409, "no session saved yet: save two trials or two raters first");
    const std::vector<std::string> args = {"reliability", "--long", table.string(), "--out", out.string()};
    int code;
    std::ostringstream messages; // soma stats writes its errors to stderr: the rater should read them
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        std::streambuf* console = std::cerr.rdbuf(messages.rdbuf());
        code = runStatsCommand(args);
        std::cerr.rdbuf(console);
    }
    std::cerr << messages.str();
    if (code != 0) {
        std::string why = messages.str();
        while (!why.empty() && why.back() == '\n') why.pop_back();
        why = why.substr(why.rfind('\n') == std::string::npos ? 0 : why.rfind('\n') + 1);
        throw ApiError(422,
                       fmt::format("soma stats reliability failed (exit {}): {} (it needs at least three subjects, "
                                   "each measured by every rater in every trial)",
                                   code, why));
    }
    return {{"report", "/report/reliability/report.html"}};
}

void ServeApi::warmScans(std::uintmax_t budget, const std::atomic<bool>& stop) {
    std::uintmax_t read = 0;
    for (const ScanEntry& s : listScans(impl_->root)) {
        if (stop || read + s.bytes > budget) break;
        read += s.bytes;
        try {
            impl_->run(impl_->scanFile(s.id), {}, {"scan.mesh"});
        } catch (const std::exception&) {
            // not a scan acquire.file reads: its own request names the problem
        }
    }
}

fs::path ServeApi::reportFile(const std::string& relative) const {
    return resolveInside(fs::weakly_canonical(impl_->work), relative);
}

} // namespace soma::nodes::serve
