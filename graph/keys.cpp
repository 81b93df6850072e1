#include "graph/keys.h"

#include "graph/atomic_file.h"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace soma::graph {

namespace fs = std::filesystem;

FileHashes::FileHashes(fs::path store) : store_(std::move(store)) {
    if (store_.empty()) return;
    std::ifstream in(store_);
    if (!in) return;
    // The store is only a shortcut: anything unreadable is ignored and recomputed.
    auto json = nlohmann::json::parse(in, nullptr, false);
    if (!json.is_object()) return;
    for (const auto& [path, e] : json.items()) {
        Hash128 hash;
        if (e.is_object() && e.value("size", -1) >= 0 && Hash128::fromHex(e.value("hash", ""), hash))
            entries_[path] = {e["size"].get<std::uintmax_t>(), e.value("mtime", std::int64_t{0}), hash};
    }
}

Hash128 FileHashes::hash(const fs::path& file) {
    std::error_code ec;
    fs::path canonical = fs::canonical(file, ec);
    if (ec) throw std::runtime_error(file.string() + ": " + ec.message());
    std::uintmax_t size = fs::file_size(canonical, ec);
    if (ec) throw std::runtime_error(file.string() + ": " + ec.message());
    auto mtime = static_cast<std::int64_t>(fs::last_write_time(canonical, ec).time_since_epoch().count());
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = entries_.find(canonical.string());
        if (it != entries_.end() && it->second.size == size && it->second.mtime == mtime) return it->second.hash;
    }
    Hash128 hash = hashFile(canonical);
    std::lock_guard<std::mutex> lock(mutex_);
    entries_[canonical.string()] = {size, mtime, hash};
    return hash;
}

void FileHashes::save() const {
    if (store_.empty()) return;
    nlohmann::json json = nlohmann::json::object();
    {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& [path, e] : entries_)
            json[path] = {{"size", e.size}, {"mtime", e.mtime}, {"hash", e.hash.hex()}};
    }
    writeFileAtomically(store_, json.dump(1));
}

std::string cacheSalt(const std::string& salts, const std::string& type) {
    std::string salt;
    std::stringstream entries(salts);
    for (std::string entry; std::getline(entries, entry, ',');) {
        const auto equals = entry.find('=');
        if (equals == std::string::npos)
            salt += "*=" + entry + ";";
        else if (entry.compare(0, equals, type) == 0)
            salt += entry + ";";
    }
    return salt;
}

std::map<std::string, NodeKey> computeKeys(const Pipeline& pipeline, FileHashes& files) {
    std::map<std::string, NodeKey> keys;
    const char* salts = std::getenv("SOMA_CACHE_SALT");
    std::vector<Diagnostic> problems;
    for (const NodeInstance& node : pipeline.nodes) { // topological: inputs first
        NodeKey key;
        Hasher hasher;
        hasher.field(kCacheFormatVersion).field(node.type->name).field(static_cast<std::uint64_t>(node.type->version));
        if (salts && *salts) {
            const std::string salt = cacheSalt(salts, node.type->name);
            if (!salt.empty()) hasher.field("salt").field(salt); // unsalted keys stay as they were
        }
        for (const auto& [name, value] : node.params.all()) {
            const ParamDecl* decl = node.type->param(name);
            if (decl->kind == ParamKind::Path) {
                fs::path p = std::get<std::string>(value);
                if (p.is_relative()) p = pipeline.baseDir / p;
                try {
                    key.files[name] = files.hash(p);
                } catch (const std::exception& e) {
                    auto loc = node.paramLocs.count(name) ? node.paramLocs.at(name) : node.where;
                    problems.push_back({loc, "node '" + node.id + "': cannot read file: " + e.what()});
                }
                hasher.field(name).field(key.files[name]);
            } else {
                key.params[name] = canonicalText(value);
                hasher.field(name).field(key.params[name]);
            }
        }
        for (const auto& [port, ref] : node.inputs) {
            key.inputs[port] = keys.at(ref.node).outputs.at(ref.port);
            hasher.field(port).field(key.inputs[port]);
        }
        key.node = hasher.digest();
        for (const PortDecl& port : node.type->outputs) {
            Hasher out;
            out.field(key.node).field(port.name);
            key.outputs[port.name] = out.digest();
        }
        keys[node.id] = std::move(key);
    }
    if (!problems.empty()) throw PipelineError(problems);
    return keys;
}

} // namespace soma::graph
