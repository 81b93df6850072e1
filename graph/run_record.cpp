#include "graph/run_record.h"

#include "graph/atomic_file.h"

#include <unistd.h>

#include <ctime>
#include <fstream>

namespace soma::graph {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string utcStamp(const char* format) {
    std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof text, format, &utc);
    return text;
}

} // namespace

std::string newRunId() { return utcStamp("%Y%m%dT%H%M%SZ") + "-" + std::to_string(::getpid()); }

std::string utcNow() { return utcStamp("%Y-%m-%dT%H:%M:%SZ"); }

std::optional<json> readRunRecord(const fs::path& dir) {
    std::ifstream in(dir / "run.json");
    if (!in) return std::nullopt;
    json record = json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (!record.is_object()) return std::nullopt;
    return record;
}

std::optional<fs::path> retireEarlierResults(const fs::path& dir, const std::set<std::string>& keep,
                                             const std::string& before) {
    if (!fs::is_directory(dir)) return std::nullopt;
    std::vector<fs::path> earlier;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && !keep.count(e.path().filename().string()) && e.path().filename() != "run.json")
            earlier.push_back(e.path());
    std::optional<json> record = readRunRecord(dir);
    // Only a good run's record left: every file it names is being replaced, the new record
    // replaces it too. A failed run's record is kept: it says why the results went.
    bool failedRecord = record && record->value("status", "") == "failed";
    if (earlier.empty() && !failedRecord) return std::nullopt;
    if (fs::exists(dir / "run.json")) earlier.push_back(dir / "run.json");
    std::string id = record ? record->value("id", std::string()) : std::string();
    if (id.empty() || id.find_first_of("/\\.") != std::string::npos) id = "unrecorded-" + before;
    fs::path stale = dir / "stale" / id;
    // The same id twice (a record left by a crash): a fresh folder, never a merge.
    for (int n = 2; fs::exists(stale); ++n) stale = dir / "stale" / (id + "." + std::to_string(n));
    fs::create_directories(stale);
    for (const fs::path& file : earlier) fs::rename(file, stale / file.filename());
    return stale;
}

void writeRunRecord(const fs::path& dir, const json& record) {
    fs::create_directories(dir);
    writeFileAtomically(dir / "run.json", record.dump(1) + "\n");
}

std::optional<json> runRecordFor(const fs::path& file) {
    std::optional<json> record = readRunRecord(file.parent_path());
    if (!record || !record->contains("outputs") || !(*record)["outputs"].is_object()) return std::nullopt;
    if (!(*record)["outputs"].contains(file.filename().string())) return std::nullopt;
    return record;
}

} // namespace soma::graph
