#include "graph/cache.h"

#include "graph/atomic_file.h"

#include <signal.h>

#include <cerrno>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>

namespace soma::graph {

std::filesystem::path defaultCacheDir() {
    if (const char* env = std::getenv("SOMA_CACHE")) return env;
    return ".soma-cache";
}

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kManifest = "manifest.json";
constexpr const char* kStem = "value";
constexpr int kEntryFormat = 1;

std::optional<json> readJson(const fs::path& file) {
    std::ifstream in(file);
    if (!in) return std::nullopt;
    json parsed = json::parse(in, nullptr, false);
    if (parsed.is_discarded()) return std::nullopt;
    return parsed;
}

std::uintmax_t folderBytes(const fs::path& dir) {
    std::uintmax_t total = 0;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
        if (it->is_regular_file(ec)) total += it->file_size(ec);
    return total;
}

// Test hook: pause between writing an entry's payload and publishing it, so a test can kill
// the process in the middle of a cache write.
void faultInjectionPause() {
    if (const char* ms = std::getenv("SOMA_TEST_CACHE_WRITE_DELAY_MS"))
        std::this_thread::sleep_for(std::chrono::milliseconds(std::atoi(ms)));
}

// A temporary folder is abandoned when the process that made it ("<key>.<pid>.<n>.tmp") is gone.
bool abandoned(const fs::path& temp) {
    std::string name = temp.filename().string();
    std::size_t first = name.find('.'), second = name.find('.', first + 1);
    if (first == std::string::npos || second == std::string::npos) return true;
    long pid = std::atol(name.substr(first + 1, second - first - 1).c_str());
    return pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH);
}

} // namespace

DiskCache::DiskCache(fs::path root) : root_(std::move(root)) {
    fs::create_directories(root_ / "objects");
    fs::create_directories(root_ / "tmp");
    fs::path tag = root_ / "CACHEDIR.TAG";
    if (!fs::exists(tag))
        writeFileAtomically(tag, "Signature: 8a477f597d28d172789f06886806bc55\n# Somagraph cache: safe to delete.\n");
}

fs::path DiskCache::entryDir(const Hash128& key) const {
    std::string hex = key.hex();
    return root_ / "objects" / hex.substr(0, 2) / hex.substr(2);
}

bool DiskCache::contains(const Hash128& key) const { return fs::exists(entryDir(key) / kManifest); }

std::optional<json> DiskCache::manifest(const Hash128& key) const { return readJson(entryDir(key) / kManifest); }

void DiskCache::discard(const fs::path& entry) const {
    // Rename first so no reader ever sees a half-deleted entry.
    std::error_code ec;
    fs::path doomed = uniqueTempName(root_ / "tmp", "discard");
    fs::rename(entry, doomed, ec);
    fs::remove_all(ec ? entry : doomed, ec);
}

DiskCache::Loaded DiskCache::load(const Hash128& key, const ValueType& type) const {
    fs::path dir = entryDir(key);
    std::error_code ec;
    if (!fs::exists(dir, ec)) return {};
    auto damaged = [&](const std::string& why) {
        discard(dir);
        return Loaded{nullptr, "cache entry " + key.hex() + " is damaged (" + why + "); recomputing"};
    };
    std::optional<json> manifest = readJson(dir / kManifest);
    if (!manifest || !manifest->is_object()) return damaged("manifest missing or not valid JSON");
    try {
        if (manifest->at("format").get<int>() != kEntryFormat) return damaged("unknown entry format");
        if (manifest->at("key").get<std::string>() != key.hex()) return damaged("manifest is for another key");
        if (manifest->at("value_type").get<std::string>() != type.name)
            return damaged("holds a " + manifest->at("value_type").get<std::string>() + ", expected a " + type.name);
        for (const json& file : manifest->at("files")) {
            fs::path path = dir / file.at("name").get<std::string>();
            std::uintmax_t size = fs::file_size(path, ec);
            if (ec) return damaged(file.at("name").get<std::string>() + " is missing");
            if (size != file.at("size").get<std::uintmax_t>())
                return damaged(file.at("name").get<std::string>() + " has " + std::to_string(size) +
                               " bytes, manifest says " + std::to_string(file.at("size").get<std::uintmax_t>()));
            if (hashFile(path).hex() != file.at("hash").get<std::string>())
                return damaged(file.at("name").get<std::string>() + " does not match its checksum");
        }
    } catch (const std::exception& e) {
        return damaged(std::string("bad manifest: ") + e.what());
    }
    try {
        ValuePtr value = type.load(dir, kStem);
        fs::last_write_time(dir / kManifest, fs::file_time_type::clock::now(), ec); // LRU order for gc
        return {value, {}};
    } catch (const std::exception& e) {
        return damaged(e.what());
    }
}

void DiskCache::store(const Hash128& key, const Value& value, const ValueType& type, json manifest) const {
    fs::path final = entryDir(key);
    if (contains(key)) return;
    fs::path temp = uniqueTempName(root_ / "tmp", key.hex());
    fs::create_directories(temp);
    try {
        std::vector<std::string> names = type.save(value, temp, kStem);
        json files = json::array();
        for (const std::string& name : names) {
            syncToDisk(temp / name);
            files.push_back(
                {{"name", name}, {"size", fs::file_size(temp / name)}, {"hash", hashFile(temp / name).hex()}});
        }
        faultInjectionPause();
        manifest["format"] = kEntryFormat;
        manifest["key"] = key.hex();
        manifest["value_type"] = type.name;
        manifest["content_hash"] = value.contentHash().hex();
        manifest["files"] = files;
        writeFileAtomically(temp / kManifest, manifest.dump(1));
        fs::create_directories(final.parent_path());
        std::error_code ec;
        fs::rename(temp, final, ec); // fails when another process published the same key first
        if (ec)
            fs::remove_all(temp, ec);
        else
            syncToDisk(final.parent_path());
    } catch (...) {
        std::error_code ec;
        fs::remove_all(temp, ec);
        throw;
    }
}

std::vector<json> DiskCache::list() const {
    std::vector<json> entries;
    std::error_code ec;
    for (auto& shard : fs::directory_iterator(root_ / "objects", ec))
        for (auto& entry : fs::directory_iterator(shard.path(), ec)) {
            json manifest = readJson(entry.path() / kManifest).value_or(json{{"key", "?"}, {"damaged", true}});
            manifest["bytes"] = folderBytes(entry.path());
            manifest["last_used"] =
                static_cast<std::int64_t>(std::chrono::duration_cast<std::chrono::seconds>(
                                              fs::last_write_time(entry.path() / kManifest, ec).time_since_epoch())
                                              .count());
            entries.push_back(std::move(manifest));
        }
    return entries;
}

std::uintmax_t DiskCache::diskUsage() const { return folderBytes(root_); }

DiskCache::GcReport DiskCache::gc(std::uintmax_t maxBytes) const {
    GcReport report;
    std::error_code ec;
    for (auto& temp : fs::directory_iterator(root_ / "tmp", ec))
        if (abandoned(temp.path())) {
            report.freedBytes += folderBytes(temp.path());
            fs::remove_all(temp.path(), ec);
            ++report.removedTemps;
        }
    struct Entry {
        fs::path dir;
        fs::file_time_type used;
        std::uintmax_t bytes;
    };
    std::vector<Entry> entries;
    for (auto& shard : fs::directory_iterator(root_ / "objects", ec))
        for (auto& entry : fs::directory_iterator(shard.path(), ec))
            entries.push_back(
                {entry.path(), fs::last_write_time(entry.path() / kManifest, ec), folderBytes(entry.path())});
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.used > b.used; });
    for (const Entry& e : entries) {
        if (report.keptBytes + e.bytes <= maxBytes) {
            report.keptBytes += e.bytes;
            continue;
        }
        discard(e.dir);
        report.freedBytes += e.bytes;
        ++report.removedEntries;
    }
    return report;
}

void DiskCache::clear() const {
    std::error_code ec;
    for (const char* sub : {"objects", "index"}) {
        fs::path doomed = uniqueTempName(root_ / "tmp", std::string("clear-") + sub);
        fs::rename(root_ / sub, doomed, ec);
        if (!ec) fs::remove_all(doomed, ec);
    }
    fs::create_directories(root_ / "objects");
}

void DiskCache::recordRun(const std::string& pipeline, const std::string& node, const json& components) const {
    writeFileAtomically(root_ / "index" / pipeline / (node + ".json"), components.dump(1));
}

std::optional<json> DiskCache::lastRun(const std::string& pipeline, const std::string& node) const {
    return readJson(root_ / "index" / pipeline / (node + ".json"));
}

ValuePtr MemoryCache::get(const Hash128& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = index_.find(key);
    if (it == index_.end()) return nullptr;
    order_.splice(order_.begin(), order_, it->second);
    return it->second->second;
}

void MemoryCache::put(const Hash128& key, ValuePtr value) {
    std::size_t size = value->byteSize();
    std::lock_guard<std::mutex> lock(mutex_);
    if (size > budget_) return; // would evict everything and still not fit
    if (auto it = index_.find(key); it != index_.end()) {
        used_ -= it->second->second->byteSize();
        order_.erase(it->second);
        index_.erase(it);
    }
    order_.emplace_front(key, std::move(value));
    index_[key] = order_.begin();
    used_ += size;
    while (used_ > budget_) {
        used_ -= order_.back().second->byteSize();
        index_.erase(order_.back().first);
        order_.pop_back();
    }
}

std::size_t MemoryCache::bytes() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return used_;
}

} // namespace soma::graph
