#include "graph/cli.h"

#include "graph/atomic_file.h"
#include "graph/cli_help.h"
#include "graph/evaluator.h"
#include "graph/hash.h"
#include "graph/run_record.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace soma::graph {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Ctrl-C asks running nodes to stop at their next progress report; a second one kills.
std::atomic<bool> gCancel{false};
extern "C" void onInterrupt(int) {
    gCancel = true;
    std::signal(SIGINT, SIG_DFL);
}

struct CommonOptions {
    std::string cacheDir;
    std::vector<std::string> sets;
    bool quiet = false, jsonLog = false;

    fs::path cache() const { return cacheDir.empty() ? defaultCacheDir() : fs::path(cacheDir); }
    std::vector<Override> overrides() const {
        std::vector<Override> list;
        for (const std::string& s : sets) list.push_back(Override::parse(s));
        return list;
    }
};

std::string describeParam(const ParamDecl& p) {
    std::ostringstream text;
    text << paramKindName(p.kind);
    if (p.kind == ParamKind::Enum) {
        text << " {";
        for (std::size_t i = 0; i < p.choices.size(); ++i) text << (i ? "|" : "") << p.choices[i];
        text << "}";
    }
    if (p.min || p.max)
        text << " in [" << (p.min ? displayText(*p.min) : "-inf") << ", " << (p.max ? displayText(*p.max) : "inf")
             << "]";
    return text.str();
}

std::string defaultText(const ParamDecl& p) { return p.defaultValue ? displayText(*p.defaultValue) : "(required)"; }

void printNode(std::ostream& out, const NodeType& t) {
    out << t.name << "  v" << t.version << (t.interface.empty() ? "" : "  interface " + t.interface) << "\n  " << t.doc
        << "\n";
    for (const PortDecl& p : t.inputs)
        out << "  in   " << p.name << ": " << p.type << (p.optional ? " (optional)" : "") << "  " << p.doc << "\n";
    for (const PortDecl& p : t.outputs) out << "  out  " << p.name << ": " << p.type << "  " << p.doc << "\n";
    for (const ParamDecl& p : t.params)
        out << "  param " << p.name << " = " << defaultText(p) << (p.unit.empty() ? "" : " " + p.unit) << "  ["
            << describeParam(p) << "]  " << p.doc << "\n";
}

/// Serialises event output from worker threads: text lines, JSON lines, or progress bars.
class Logger {
public:
    explicit Logger(const CommonOptions& o) : quiet_(o.quiet), json_(o.jsonLog), tty_(::isatty(2)) {}

    void operator()(const NodeEvent& e) {
        if (json_) {
            json line = {{"event", kindName(e.kind)}, {"node", e.node}};
            if (!e.message.empty()) line["message"] = e.message;
            if (e.kind == NodeEvent::Progress) {
                line["fraction"] = e.fraction;
                line["elapsed_s"] = e.elapsed;
                if (e.remaining >= 0) line["remaining_s"] = e.remaining;
            }
            if (e.kind == NodeEvent::Finished) line["state"] = nodeStateName(e.state), line["seconds"] = e.seconds;
            std::cerr << line.dump() << "\n";
            return;
        }
        if (e.kind == NodeEvent::Warning) {
            std::cerr << "warning: " << e.node << ": " << e.message << "\n";
            return;
        }
        if (quiet_) return;
        if (e.kind == NodeEvent::Progress) {
            if (tty_) std::fprintf(stderr, "\r  %-20s %s\033[K", e.node.c_str(), progressBar(e).c_str());
            return;
        }
        if (e.kind == NodeEvent::Started && tty_) std::fprintf(stderr, "\r  %-20s running\033[K", e.node.c_str());
        if (e.kind == NodeEvent::Finished)
            std::fprintf(stderr, "%s  %-20s %s in %.3f s\n", tty_ ? "\r\033[K" : "", e.node.c_str(),
                         nodeStateName(e.state), e.seconds);
    }
    void message(const std::string& text) const {
        if (!quiet_ && !json_) std::cerr << text << "\n";
    }

private:
    // "[######..............]  30%  Poisson solve, 12 s left"
    static std::string progressBar(const NodeEvent& e) {
        constexpr int width = 20;
        int filled = static_cast<int>(e.fraction * width + 0.5);
        std::string bar = "[" + std::string(filled, '#') + std::string(width - filled, '.') + "]";
        char tail[64] = "";
        if (e.remaining >= 1) std::snprintf(tail, sizeof tail, ", %s left", durationText(e.remaining).c_str());
        char text[96];
        std::snprintf(text, sizeof text, " %3.0f%%  ", 100 * e.fraction);
        return bar + text + e.message + tail;
    }
    static std::string durationText(double seconds) {
        char text[32];
        if (seconds < 60)
            std::snprintf(text, sizeof text, "%.0f s", std::ceil(seconds));
        else
            std::snprintf(text, sizeof text, "%d min %02d s", int(seconds) / 60, int(seconds) % 60);
        return text;
    }
    static const char* kindName(NodeEvent::Kind k) {
        return k == NodeEvent::Started    ? "started"
               : k == NodeEvent::Progress ? "progress"
               : k == NodeEvent::Finished ? "finished"
                                          : "warning";
    }
    bool quiet_, json_, tty_;
};

std::vector<PortRef> parseTargets(const Pipeline& pipeline, const std::vector<std::string>& texts) {
    std::vector<PortRef> targets;
    std::vector<Diagnostic> problems;
    for (const std::string& text : texts) {
        std::size_t dot = text.find('.');
        PortRef ref{
            text.substr(0, dot), dot == std::string::npos ? "" : text.substr(dot + 1), {"--target " + text, 0, 0}};
        const NodeInstance* node = pipeline.find(ref.node);
        if (!node) {
            std::vector<std::string> ids;
            for (const NodeInstance& n : pipeline.nodes) ids.push_back(n.id);
            std::string near = nearestName(ref.node, ids);
            problems.push_back(
                {ref.where, "no node '" + ref.node + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)")});
        } else if (ref.port.empty() && !node->type->isSink())
            for (const PortDecl& port : node->type->outputs) targets.push_back({ref.node, port.name, ref.where});
        else if (!ref.port.empty() && !node->type->output(ref.port))
            problems.push_back({ref.where, "node '" + ref.node + "' has no output '" + ref.port + "'"});
        else
            targets.push_back(ref);
    }
    if (!problems.empty()) throw PipelineError(problems);
    return targets;
}

// Each result file is written beside its final name and renamed, so a failure mid-way never
// leaves a half-written result or destroys the previous one. Files of an earlier run that this
// run does not write again move to stale/ first (run_record.h). Returns file name -> output.
std::map<std::string, std::string> writeResults(const RunResult& result, const Registries& registries,
                                                const fs::path& dir, const std::string& runId) {
    fs::create_directories(dir);
    fs::path staging = uniqueTempName(dir, ".staging");
    fs::create_directories(staging);
    std::map<std::string, std::string> written;
    try {
        for (const auto& [name, value] : result.values) {
            const ValueType& type = *registries.values.find(value->typeName());
            for (const std::string& file : type.save(*value, staging, name)) written[file] = name;
        }
        std::set<std::string> keep;
        for (const auto& [file, output] : written) keep.insert(file);
        retireEarlierResults(dir, keep, runId);
        for (const auto& [file, output] : written) fs::rename(staging / file, dir / file);
    } catch (...) {
        fs::remove_all(staging);
        throw;
    }
    fs::remove_all(staging);
    return written;
}

// run.json: what made the folder's files (run_record.h).
json runRecord(const std::string& id, const Pipeline& pipeline, const CommonOptions& common,
               const std::string& started) {
    json overrides = json::array();
    for (const Override& o : common.overrides()) overrides.push_back(o.key + "=" + o.value);
    return {{"id", id},
            {"pipeline",
             {{"name", pipeline.name},
              {"file", fs::absolute(pipeline.file).lexically_normal().string()},
              {"xxh3_128", hashFile(pipeline.file).hex()}}},
            {"overrides", overrides},
            {"started", started},
            {"outputs", json::object()}};
}

int commandRun(const Registries& registries, const CommonOptions& common, const std::string& file,
               const std::vector<std::string>& targetTexts, int jobs, std::size_t memoryMb,
               const std::string& resultsDir) {
    Pipeline pipeline = loadPipeline(file, registries.nodes, common.overrides());
    std::vector<PortRef> targets = parseTargets(pipeline, targetTexts);
    DiskCache disk(common.cache());
    MemoryCache memory(memoryMb << 20);
    FileHashes files(disk.root() / "files.json");
    Evaluator evaluator(pipeline, registries.values, &disk, &memory, files);
    files.save();
    Logger logger(common);
    RunOptions options;
    options.targets = targets;
    options.jobs = jobs;
    options.onEvent = [&](const NodeEvent& e) { logger(e); };
    options.cancel = &gCancel;
    std::signal(SIGINT, onInterrupt);
    const std::string runId = newRunId();
    json record = runRecord(runId, pipeline, common, utcNow());
    for (const std::string& t : targetTexts) record["targets"].push_back(t);
    const fs::path dir = fs::path(resultsDir) / pipeline.name;
    auto start = std::chrono::steady_clock::now();
    RunResult result = evaluator.run(options);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!result.ok) {
        std::cerr << "error: " << result.error << "\n";
        // Nothing of an earlier run may pass for this run's result.
        if (auto stale = retireEarlierResults(dir, {}, runId))
            std::cerr << "note: the earlier results in " << dir.string() << " moved to " << stale->string() << "\n";
        record.update({{"finished", utcNow()}, {"status", "failed"}, {"error", result.error}});
        writeRunRecord(dir, record);
        return kExitFailed;
    }
    std::map<std::string, std::string> written = writeResults(result, registries, dir, runId);
    for (const auto& [name, output] : written) {
        std::size_t dot = output.find('.');
        const NodeKey& key = evaluator.keys().at(output.substr(0, dot));
        auto hash = key.outputs.find(output.substr(dot + 1));
        record["outputs"][name] = {{"output", output}, {"key", hash == key.outputs.end() ? "" : hash->second.hex()}};
    }
    record.update({{"finished", utcNow()}, {"status", "ok"}, {"seconds", seconds}});
    writeRunRecord(dir, record);
    if (common.jsonLog) {
        json summary = {{"pipeline", pipeline.name},
                        {"run", runId},
                        {"seconds", seconds},
                        {"results", json::array()},
                        {"nodes", json::object()}};
        for (const auto& [name, output] : written) summary["results"].push_back((dir / name).string());
        for (const auto& [id, report] : result.nodes)
            summary["nodes"][id] = {{"state", nodeStateName(report.state)}, {"seconds", report.seconds}};
        std::cout << summary.dump(1) << "\n";
    } else if (!common.quiet) {
        std::printf("%s: %zu computed, %zu from cache, %.3f s\n", pipeline.name.c_str(),
                    result.count(NodeState::Computed),
                    result.count(NodeState::DiskHit) + result.count(NodeState::MemoryHit), seconds);
        // The measured values first: each output's declared summary fields, flags and reasons included.
        for (const auto& [output, value] : result.values) {
            std::size_t dot = output.find('.');
            const PortDecl* port = pipeline.find(output.substr(0, dot))->type->output(output.substr(dot + 1));
            if (std::string report = port ? value->report(port->summary) : ""; !report.empty())
                std::printf("%s:\n%s", output.c_str(), report.c_str());
        }
        std::printf("%zu files in %s/ (run %s):\n", written.size(), dir.c_str(), runId.c_str());
        std::string line = " ";
        for (const auto& [name, output] : written) {
            if (line.size() + name.size() > 100) std::printf("%s\n", line.c_str()), line = " ";
            line += " " + name;
        }
        std::printf("%s\n", line.c_str());
    }
    return 0;
}

// A node is cached when all its outputs are on disk; otherwise it will compute when needed.
std::string cacheState(const NodeInstance& node, const NodeKey& key, const DiskCache& disk) {
    if (node.type->isSink()) return "sink";
    std::size_t present = 0;
    for (const auto& [port, hash] : key.outputs) present += disk.contains(hash);
    return present == key.outputs.size() ? "cached" : present ? "partly cached" : "stale";
}

int commandGraph(const Registries& registries, const CommonOptions& common, const std::string& file, bool dot) {
    Pipeline pipeline = loadPipeline(file, registries.nodes, common.overrides());
    DiskCache disk(common.cache());
    FileHashes files(disk.root() / "files.json");
    std::map<std::string, NodeKey> keys = computeKeys(pipeline, files);
    if (dot) {
        std::cout << "digraph \"" << pipeline.name << "\" {\n  rankdir=LR;\n  node [shape=box, style=filled];\n";
        for (const NodeInstance& node : pipeline.nodes) {
            std::string state = cacheState(node, keys.at(node.id), disk);
            std::cout << "  \"" << node.id << "\" [label=\"" << node.id << "\\n"
                      << node.type->name << "\\n"
                      << state << "\", fillcolor=\""
                      << (state == "cached" ? "palegreen"
                          : state == "sink" ? "lightblue"
                                            : "khaki")
                      << "\"];\n";
            for (const auto& [port, ref] : node.inputs)
                std::cout << "  \"" << ref.node << "\" -> \"" << node.id << "\" [label=\"" << ref.port << " -> " << port
                          << "\"];\n";
        }
        std::cout << "}\n";
        return 0;
    }
    std::cout << pipeline.name << " (" << pipeline.file.string() << ")\n";
    for (const NodeInstance& node : pipeline.nodes) {
        std::cout << "  " << node.id << "  " << node.type->name << "  [" << cacheState(node, keys.at(node.id), disk)
                  << "]\n";
        for (const auto& [port, ref] : node.inputs) std::cout << "      " << port << " <- " << ref.str() << "\n";
    }
    return 0;
}

void explainChanges(const json& now, const json& before, const Pipeline& pipeline, const DiskCache& disk,
                    const std::map<std::string, NodeKey>& keys) {
    if (now["type"] != before["type"])
        std::cout << "  type changed: " << before["type"] << " -> " << now["type"] << "\n";
    if (now["version"] != before["version"])
        std::cout << "  algorithm version changed: " << before["version"] << " -> " << now["version"] << "\n";
    for (const char* group : {"params", "files"})
        for (const auto& [name, value] : now[group].items()) {
            if (!before[group].contains(name))
                std::cout << "  " << group << " '" << name << "' is new: " << value << "\n";
            else if (before[group][name] != value)
                std::cout << "  " << (std::string(group) == "files" ? "content of file parameter '" : "parameter '")
                          << name << "' changed: " << before[group][name] << " -> " << value << "\n";
        }
    for (const auto& [port, input] : now["inputs"].items()) {
        if (before["inputs"].contains(port) && before["inputs"][port]["key"] == input["key"]) continue;
        std::string up = input["from"].get<std::string>();
        up = up.substr(0, up.find('.'));
        std::cout << "  input '" << port << "' changed: upstream " << input["from"].get<std::string>() << " is "
                  << cacheState(*pipeline.find(up), keys.at(up), disk) << " with a new key (see `soma explain "
                  << pipeline.file.string() << " " << up << "`)\n";
    }
}

// Which run wrote the node's outputs into the results folder, and whether they are this key's.
void explainResults(const fs::path& dir, const std::string& id, const NodeKey& key) {
    std::optional<json> found = readRunRecord(dir);
    if (!found) return;
    const json& record = *found;
    const json outputs = record.value("outputs", json::object());
    for (const auto& [name, output] : outputs.items()) {
        std::string ref = output.value("output", "");
        if (ref.rfind(id + ".", 0) != 0) continue;
        auto hash = key.outputs.find(ref.substr(id.size() + 1));
        bool current = hash != key.outputs.end() && hash->second.hex() == output.value("key", "");
        std::cout << "  result " << (dir / name).string() << ": run " << record.value("id", "?") << " ("
                  << record.value("finished", "?") << "), "
                  << (current ? "this key" : "another key: run again to update it") << "\n";
    }
    if (record.value("status", "") == "failed")
        std::cout << "  the last run into " << dir.string() << " (" << record.value("id", "?")
                  << ") failed: " << record.value("error", "") << "\n";
}

int commandExplain(const Registries& registries, const CommonOptions& common, const std::string& file,
                   const std::string& id, const std::string& resultsDir) {
    Pipeline pipeline = loadPipeline(file, registries.nodes, common.overrides());
    const NodeInstance* node = pipeline.find(id);
    if (!node) {
        std::cerr << "error: pipeline " << pipeline.name << " has no node '" << id << "'\n";
        return kExitUsage;
    }
    DiskCache disk(common.cache());
    FileHashes files(disk.root() / "files.json");
    std::map<std::string, NodeKey> keys = computeKeys(pipeline, files);
    const NodeKey& key = keys.at(id);
    json now = keyComponents(*node, key);
    std::cout << id << " (" << node->type->name << " v" << node->type->version << ")\n  key " << key.node.hex() << "\n";
    for (const auto& [name, value] : now["params"].items()) std::cout << "  param " << name << " = " << value << "\n";
    for (const auto& [name, value] : now["files"].items())
        std::cout << "  file " << name << " content " << value << "\n";
    for (const auto& [port, input] : now["inputs"].items())
        std::cout << "  input " << port << " <- " << input["from"].get<std::string>() << " "
                  << input["key"].get<std::string>() << "\n";
    for (const auto& [port, hash] : key.outputs)
        std::cout << "  output " << port << " " << hash.hex() << (disk.contains(hash) ? " cached" : " not cached")
                  << "\n";
    explainResults(fs::path(resultsDir) / pipeline.name, id, key);
    std::string state = cacheState(*node, key, disk);
    std::cout << "state: " << state << "\n";
    if (state == "cached" || state == "sink") return 0;
    std::optional<json> before = disk.lastRun(pipeline.name, id);
    if (!before) {
        std::cout << "  no earlier run of this node is recorded in " << disk.root().string() << "\n";
        return 0;
    }
    if ((*before)["key"] == now["key"]) {
        std::cout << "  the key is unchanged since the last run, but its cache entry is gone (cleared, collected or "
                     "damaged)\n";
        return 0;
    }
    std::cout << "  since the last run:\n";
    explainChanges(now, *before, pipeline, disk, keys);
    return 0;
}

std::string humanBytes(std::uintmax_t bytes) {
    char text[32];
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
    double value = static_cast<double>(bytes);
    int unit = 0;
    while (value >= 1024 && unit < 4) value /= 1024, ++unit;
    std::snprintf(text, sizeof text, unit ? "%.1f %s" : "%.0f %s", value, units[unit]);
    return text;
}

std::uintmax_t parseBytes(const std::string& text) {
    std::size_t end = 0;
    double value = std::stod(text, &end);
    std::string suffix = text.substr(end);
    std::uintmax_t scale = suffix.empty() || suffix == "B" ? 1
                           : suffix == "K"                 ? 1ull << 10
                           : suffix == "M"                 ? 1ull << 20
                           : suffix == "G"                 ? 1ull << 30
                           : suffix == "T"                 ? 1ull << 40
                                                           : 0;
    if (scale == 0 || value < 0)
        throw std::invalid_argument("size '" + text + "': expected a number with K, M, G or T");
    return static_cast<std::uintmax_t>(value * static_cast<double>(scale));
}

int commandCache(const CommonOptions& common, const std::string& action, const std::string& maxSize) {
    DiskCache disk(common.cache());
    if (action == "ls") {
        std::vector<json> entries = disk.list();
        std::sort(entries.begin(), entries.end(),
                  [](const json& a, const json& b) { return a.value("last_used", 0) > b.value("last_used", 0); });
        for (const json& e : entries)
            std::printf("%s  %10s  %-12s %s.%s (%s v%d)\n", e.value("key", "?").c_str(),
                        humanBytes(e.value("bytes", 0)).c_str(), e.value("value_type", "?").c_str(),
                        e.value("node", "?").c_str(), e.value("port", "?").c_str(), e.value("type", "?").c_str(),
                        e.value("version", 0));
        std::printf("%zu entries in %s\n", entries.size(), disk.root().c_str());
    } else if (action == "du") {
        std::printf("%s  %s\n", humanBytes(disk.diskUsage()).c_str(), disk.root().c_str());
    } else if (action == "gc") {
        DiskCache::GcReport r = disk.gc(parseBytes(maxSize));
        std::printf("removed %zu entries and %zu abandoned writes, freed %s, kept %s\n", r.removedEntries,
                    r.removedTemps, humanBytes(r.freedBytes).c_str(), humanBytes(r.keptBytes).c_str());
    } else {
        disk.clear();
        std::printf("cleared %s\n", disk.root().c_str());
    }
    return 0;
}

// "made by run ..." for a file a `soma run` wrote (its run.json lists it), or nothing.
std::string madeBy(const fs::path& file) {
    std::optional<json> record = runRecordFor(file);
    if (!record) return "";
    std::ostringstream out;
    const json& output = (*record)["outputs"][file.filename().string()];
    out << "made by run " << record->value("id", "?") << " of " << (*record)["pipeline"].value("file", "?") << " ("
        << record->value("status", "?") << ", " << record->value("started", "?") << " to "
        << record->value("finished", "?") << "), output " << output.value("output", "?") << ", cache key "
        << output.value("key", "?");
    std::string overrides;
    const json given = record->value("overrides", json::array());
    for (const json& o : given) overrides += " --set " + o.get<std::string>();
    out << (overrides.empty() ? "" : ", with" + overrides) << "\n";
    if (file.parent_path().parent_path().filename() == "stale")
        out << "stale: a later run of the same folder did not produce this file again\n";
    return out.str();
}

int commandInspect(const Registries& registries, const std::string& file, const InspectOptions& options) {
    if (!fs::is_regular_file(file)) {
        std::cerr << "error: " << file << ": " << (fs::exists(file) ? "not a file" : "no such file") << "\n";
        return kExitUsage;
    }
    std::string ext = fs::path(file).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    auto it = registries.inspectors.find(ext);
    if (it == registries.inspectors.end()) {
        std::string known;
        for (const auto& [e, f] : registries.inspectors) known += (known.empty() ? "" : ", ") + e;
        std::cerr << "error: " << file << ": cannot inspect '" << ext << "' files; known: " << known << "\n";
        return kExitUsage;
    }
    std::cout << it->second(file, options);
    std::cout << madeBy(file);
    return 0;
}

// CLI11 says "The following arguments were not expected"; a user wants the word that was wrong,
// the command it was given to, and the option it probably meant.
std::string unexpectedArguments(CLI::App& app) {
    CLI::App* command = &app;
    for (CLI::App* sub : app.get_subcommands()) command = sub;
    const std::vector<std::string> options = longOptions(*command);
    std::string text, name = command == &app ? "soma" : "soma " + command->get_name();
    std::vector<std::string> extras = app.remaining(true);
    // After an unknown option, its value takes a positional's place: the option is the mistake.
    bool unknownOption =
        std::any_of(extras.begin(), extras.end(), [](const std::string& e) { return e.rfind("-", 0) == 0; });
    for (const std::string& extra : extras) {
        if (extra.rfind("-", 0) != 0) {
            if (!unknownOption) text += (text.empty() ? "" : "; ") + name + ": unexpected argument '" + extra + "'";
            continue;
        }
        if (!text.empty()) text += "; ";
        std::string word = extra.substr(0, extra.find('='));
        std::string near = nearestName(word, options);
        text += name + ": unknown option '" + word + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)");
    }
    std::string known;
    for (const std::string& o : options) known += (known.empty() ? "" : ", ") + o;
    return text + (known.empty() ? "" : "; its options: " + known) + " (`" + name + " --help` says more)";
}

int commandHelp(CLI::App& app, const Registries& registries, const std::string& topic, bool man,
                const std::string& version) {
    if (man) return std::cout << manPage(app, registries.nodes, version.substr(5, version.find('\n') - 5)), 0;
    if (topic.empty()) return std::cout << app.get_formatter()->make_help(&app, "soma", CLI::AppFormatMode::Normal), 0;
    if (auto extra = registries.commands.find(topic); extra != registries.commands.end())
        return extra->second.run({"--help"});
    std::vector<std::string> names;
    for (CLI::App* sub : visibleCommands(app)) {
        if (sub->get_name() == topic) return std::cout << sub->help(), 0;
        names.push_back(sub->get_name());
    }
    if (const NodeType* t = registries.nodes.find(topic)) return printNode(std::cout, *t), 0;
    for (const NodeType* t : registries.nodes.all()) names.push_back(t->name);
    std::string near = nearestName(topic, names);
    std::cerr << "error: no help on '" << topic << "'" << (near.empty() ? "" : " (did you mean '" + near + "'?)")
              << ": topics are the commands and the node types (`soma nodes` lists them)\n";
    return kExitUsage;
}

void addCommon(CLI::App* app, CommonOptions& common, bool sets) {
    app->add_option("--cache", common.cacheDir, "cache folder (default $SOMA_CACHE or .soma-cache)");
    if (sets) app->add_option("--set", common.sets, "override: name=value, node.param=value or node.type=T");
}

} // namespace

namespace {
std::string cell(std::string text) {
    for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2))
        text.replace(at, 1, "\\|");
    return text;
}
} // namespace

std::string nodeReferenceMarkdown(const NodeRegistry& nodes) {
    std::ostringstream out;
    out << "# Node reference\n\nGenerated by `soma nodes --markdown`; do not edit by hand.\n";
    std::string family;
    for (const NodeType* t : nodes.all()) {
        if (t->family() != family) out << "\n## " << (family = t->family()) << "\n";
        out << "\n### `" << t->name << "` (version " << t->version << ")\n\n" << t->doc << "\n";
        if (!t->interface.empty())
            out << "\nInterface: `" << t->interface << "` (swappable with types of the same interface).\n";
        if (!t->inputs.empty() || !t->outputs.empty()) {
            out << "\n| port | direction | type | doc |\n|---|---|---|---|\n";
            for (const PortDecl& p : t->inputs)
                out << "| `" << p.name << "` | in" << (p.optional ? " (optional)" : "") << " | " << p.type << " | "
                    << p.doc << " |\n";
            for (const PortDecl& p : t->outputs)
                out << "| `" << p.name << "` | out | " << p.type << " | " << p.doc << " |\n";
        }
        if (!t->params.empty()) {
            out << "\n| parameter | type | default | unit | doc |\n|---|---|---|---|---|\n";
            for (const ParamDecl& p : t->params)
                out << "| `" << p.name << "` | " << cell(describeParam(p)) << " | " << cell(defaultText(p)) << " | "
                    << p.unit << " | " << cell(p.doc) << " |\n";
        }
    }
    return out.str();
}

namespace {

/// The values of every command's options, and the subcommands, for runCli to dispatch on.
struct Commands {
    CommonOptions common;
    std::string file, node, action, maxSize = "10G", resultsDir = "results";
    std::vector<std::string> targets;
    int jobs = 0;
    std::size_t memoryMb = 2048;
    bool markdown = false, dot = false;
    InspectOptions inspectOptions;
    std::string topic, shell;
    bool man = false;
    std::vector<std::string> words;
    CLI::App *run = nullptr, *graph = nullptr, *explain = nullptr, *inspect = nullptr, *cache = nullptr,
             *help = nullptr, *completion = nullptr, *complete = nullptr;
    std::map<std::string, CLI::App*> extras; ///< commands registered by node families (soma validate, ...)
};

void declareCommands(CLI::App& app, const Registries& registries, Commands& c) {
    CLI::App* run = c.run = app.add_subcommand("run", "evaluate a pipeline's outputs (or --target)");
    run->add_option("pipeline", c.file, "pipeline YAML file")->required();
    addCommon(run, c.common, true);
    run->add_option("--target", c.targets, "node.port (or node) to produce instead of the pipeline's outputs");
    run->add_option("--jobs", c.jobs, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
    run->add_option("--memory", c.memoryMb, "memory cache budget in MiB (default 2048)");
    run->add_option("--results", c.resultsDir, "folder for readable copies of the outputs (default results)");
    run->add_flag("--quiet", c.common.quiet, "print warnings and errors only");
    run->add_flag("--json", c.common.jsonLog, "log events as JSON lines on stderr and a JSON summary on stdout");

    CLI::App* nodes = app.add_subcommand("nodes", "list node types with ports and parameters");
    nodes->add_option("type", c.node, "one node type");
    nodes->add_flag("--markdown", c.markdown, "write the node reference as Markdown");

    CLI::App* graph = c.graph = app.add_subcommand("graph", "print a pipeline's DAG with each node's cache state");
    graph->add_option("pipeline", c.file, "pipeline YAML file")->required();
    addCommon(graph, c.common, true);
    graph->add_flag("--dot", c.dot, "Graphviz dot output");

    CLI::App* explain = c.explain = app.add_subcommand("explain", "show a node's key components and why it is stale");
    explain->add_option("pipeline", c.file, "pipeline YAML file")->required();
    explain->add_option("node", c.node, "node id")->required();
    explain->add_option("--results", c.resultsDir, "the folder `soma run --results` wrote to (default results)");
    addCommon(explain, c.common, true);

    CLI::App* inspect = c.inspect = app.add_subcommand("inspect", "describe a .vdb grid file, a table or a mesh");
    inspect->add_option("file", c.file, "file to describe")->required();
    inspect
        ->add_option("--units", c.inspectOptions.units,
                     "a mesh's length unit: mm, cm, dm, m or auto (default: guessed)")
        ->check(CLI::IsMember({"mm", "cm", "dm", "m", "auto"}));
    inspect->add_option("--up", c.inspectOptions.up, "a mesh's up axis: x, y, z, -x, -y, -z or auto (default: guessed)")
        ->check(CLI::IsMember({"x", "y", "z", "-x", "-y", "-z", "auto"}));

    CLI::App* cache = c.cache = app.add_subcommand("cache", "list, measure, collect or clear the disk cache");
    cache->add_option("action", c.action, "ls | du | gc | clear")
        ->required()
        ->check(CLI::IsMember({"ls", "du", "gc", "clear"}));
    cache->add_option("--max-size", c.maxSize, "gc: keep at most this much, least recently used first (default 10G)");
    addCommon(cache, c.common, false);

    c.help = app.add_subcommand("help", "help on a command or a node type, or the man page (--man)");
    c.help->add_option("topic", c.topic, "a command or a node type (default: all commands)");
    c.help->add_flag("--man", c.man, "write the man page (troff): every command, option and node type");
    c.completion =
        app.add_subcommand("completion", "print the shell completion script: source <(soma completion bash)");
    c.completion->add_option("shell", c.shell, "the shell")->required()->check(CLI::IsMember({"bash"}));
    c.complete = app.add_subcommand("complete", "completion candidates for the last word (used by the script)");
    c.complete->add_option("words", c.words, "the words after `soma`, the last one being completed");
    c.complete->group(""); // hidden

    for (const auto& [name, command] : registries.commands) {
        CLI::App* sub = app.add_subcommand(name, command.doc);
        sub->prefix_command(); // everything after the name, --help included, belongs to the command
        sub->set_help_flag();
        c.extras[name] = sub;
    }
}

/// An unknown first word is a mistyped command: say so, rather than CLI11's "A subcommand is
/// required". Returns the exit code when the command line cannot be a command.
std::optional<int> checkFirstWord(CLI::App& app, int argc, char** argv) {
    std::vector<std::string> names, all;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) all.push_back(sub->get_name());
    for (const CLI::App* sub : visibleCommands(app)) names.push_back(sub->get_name()); // not the hidden `complete`
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    if (argc == 1) {
        std::cerr << app.help() << "`soma help TOPIC` helps on a command or a node type.\n";
        return kExitUsage;
    }
    const std::string first = argv[1];
    if (first[0] != '-' && std::find(all.begin(), all.end(), first) == all.end()) {
        std::string near = nearestName(first, names);
        std::cerr << "error: unknown command '" << first << "'"
                  << (near.empty() ? "" : " (did you mean '" + near + "'?)") << "; commands: " << known << "\n";
        return kExitUsage;
    }
    if (first[0] == '-' && first != "--help" && first != "-h" && first != "--version") {
        std::cerr << "error: soma: unknown option '" << first
                  << "': options follow the command, as in `soma run PIPELINE " << first << "`; commands: " << known
                  << "\n";
        return kExitUsage;
    }
    return std::nullopt;
}

/// soma nodes [TYPE] [--markdown].
int commandNodes(const Registries& registries, const std::string& node, bool markdown) {
    if (markdown) {
        std::cout << nodeReferenceMarkdown(registries.nodes);
    } else if (!node.empty()) {
        const NodeType* t = registries.nodes.find(node);
        if (!t) {
            std::string near = registries.nodes.nearest(node);
            std::cerr << "error: unknown node type '" << node << "'"
                      << (near.empty() ? "" : " (did you mean '" + near + "'?)") << "\n";
            return kExitUsage;
        }
        printNode(std::cout, *t);
    } else {
        for (const NodeType* t : registries.nodes.all()) printNode(std::cout, *t), std::cout << "\n";
    }
    return 0;
}

int dispatch(CLI::App& app, const Registries& registries, Commands& c, const std::string& version) {
    if (*c.run) return commandRun(registries, c.common, c.file, c.targets, c.jobs, c.memoryMb, c.resultsDir);
    if (*c.graph) return commandGraph(registries, c.common, c.file, c.dot);
    if (*c.explain) return commandExplain(registries, c.common, c.file, c.node, c.resultsDir);
    if (*c.inspect) return commandInspect(registries, c.file, c.inspectOptions);
    if (*c.cache) return commandCache(c.common, c.action, c.maxSize);
    if (*c.completion) return std::cout << bashCompletionScript(), 0;
    if (*c.complete) {
        if (c.words.empty()) c.words.push_back("");
        for (const std::string& w : completions(app, registries.nodes, c.words)) std::cout << w << "\n";
        return 0;
    }
    if (*c.help) return commandHelp(app, registries, c.topic, c.man, version);
    for (const auto& [name, sub] : c.extras)
        if (*sub) return registries.commands.at(name).run(sub->remaining());
    return commandNodes(registries, c.node, c.markdown);
}

} // namespace

int runCli(int argc, char** argv, const Registries& registries) {
    CLI::App app{"dataflow graphs for 3D body-scan analysis", "soma"};
    app.require_subcommand(1);
    Commands commands;
    declareCommands(app, registries, commands);
    std::string version = versionText(registries.build);
    app.set_version_flag("--version", version.substr(0, version.size() - 1)); // CLI11 adds the newline
    if (std::optional<int> exit = checkFirstWord(app, argc, argv)) return *exit;
    try {
        app.parse(argc, argv);
    } catch (const CLI::ExtrasError& e) {
        std::cerr << "error: " << unexpectedArguments(app) << "\n";
        return kExitUsage;
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e); // --help, --version
        std::string where = "soma";
        for (CLI::App* sub : app.get_subcommands()) where += " " + sub->get_name();
        std::cerr << "error: " << where << ": " << e.what() << " (`" << where << " --help` says more)\n";
        return kExitUsage;
    }
    return exitCodeOf<std::invalid_argument>([&] {
        try {
            return dispatch(app, registries, commands, version);
        } catch (const PipelineError& e) { // its message names the file and line
            std::cerr << e.what() << "\n";
            return kExitUsage;
        }
    });
}

std::optional<int> parseCommandArguments(CLI::App& app, const std::vector<std::string>& args) {
    try {
        std::vector<std::string> reversed(args.rbegin(), args.rend()); // CLI11 takes them last first
        app.parse(reversed);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : kExitUsage;
    }
    return std::nullopt;
}

} // namespace soma::graph
