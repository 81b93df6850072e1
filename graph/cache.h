#pragma once
/// \file cache.h
/// \brief The content-addressed disk cache and the byte-bounded memory cache in front of it.
///
/// Disk layout under the cache root:
///   objects/ab/cdef.../manifest.json + value.*   one entry per output key
///   tmp/                                        entries being written (renamed into objects/)
///   index/<pipeline>/<node>.json                the key components of each node's last run
///   files.json                                  file content hashes by (path, size, mtime)
/// An entry becomes visible only by the rename of its complete folder, and its manifest lists
/// the size and hash of every payload file, so a crash or a damaged file is never trusted.

#include "graph/hash.h"
#include "graph/value.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <list>
#include <mutex>
#include <optional>
#include <unordered_map>

namespace soma::graph {

class DiskCache {
public:
    explicit DiskCache(std::filesystem::path root);
    const std::filesystem::path& root() const { return root_; }

    struct Loaded {
        ValuePtr value;      ///< null when absent or damaged
        std::string warning; ///< why a present entry was not trusted (then it was removed)
    };
    /// Loads and verifies the entry for `key`, expecting a value of `type`.
    Loaded load(const Hash128& key, const ValueType& type) const;
    /// True when a complete entry exists (payload not verified).
    bool contains(const Hash128& key) const;
    /// Stores `value` under `key` with `manifest` (the engine's provenance fields); a no-op when
    /// another writer got there first. Throws std::runtime_error on I/O failure.
    void store(const Hash128& key, const Value& value, const ValueType& type, nlohmann::json manifest) const;

    std::optional<nlohmann::json> manifest(const Hash128& key) const;
    std::vector<nlohmann::json> list() const; ///< every entry's manifest plus "bytes"
    std::uintmax_t diskUsage() const;

    struct GcReport {
        std::size_t removedEntries = 0, removedTemps = 0;
        std::uintmax_t freedBytes = 0, keptBytes = 0;
    };
    /// Removes abandoned temporary folders, then least recently used entries until at most
    /// `maxBytes` remain.
    GcReport gc(std::uintmax_t maxBytes) const;
    void clear() const;

    /// Remembers the key components of a node's latest run (for `soma explain`).
    void recordRun(const std::string& pipeline, const std::string& node, const nlohmann::json& components) const;
    std::optional<nlohmann::json> lastRun(const std::string& pipeline, const std::string& node) const;

private:
    std::filesystem::path entryDir(const Hash128& key) const;
    void discard(const std::filesystem::path& entry) const;
    std::filesystem::path root_;
};

/// Thread-safe LRU of values, bounded by their byteSize().
class MemoryCache {
public:
    explicit MemoryCache(std::size_t budgetBytes) : budget_(budgetBytes) {}
    ValuePtr get(const Hash128& key);
    void put(const Hash128& key, ValuePtr value);
    std::size_t bytes() const;

private:
    struct HashOf {
        std::size_t operator()(const Hash128& h) const { return static_cast<std::size_t>(h.low ^ h.high); }
    };
    using Order = std::list<std::pair<Hash128, ValuePtr>>;
    std::size_t budget_, used_ = 0;
    Order order_; // most recently used first
    std::unordered_map<Hash128, Order::iterator, HashOf> index_;
    mutable std::mutex mutex_;
};

} // namespace soma::graph
