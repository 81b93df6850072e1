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

/// \brief The disk cache folder a command uses when none is given: $SOMA_CACHE, else
/// ".soma-cache" in the working folder.
std::filesystem::path defaultCacheDir();

class DiskCache {
public:
    /// \param root the cache folder; created when missing
    explicit DiskCache(std::filesystem::path root);
    /// \brief The cache folder.
    const std::filesystem::path& root() const { return root_; }

    struct Loaded {
        ValuePtr value;      ///< null when absent or damaged
        std::string warning; ///< why a present entry was not trusted (then it was removed)
    };
    /// \brief Loads and verifies the entry for `key`, expecting a value of `type`. A damaged
    /// entry (sizes, hashes, value type, or a ValueLoadError) is removed and reported in warning.
    /// \param key  the output key
    /// \param type the value type expected
    /// \return value null when the entry is absent or was not trusted
    Loaded load(const Hash128& key, const ValueType& type) const;
    /// \brief True when a complete entry exists (payload not verified).
    /// \param key the output key
    bool contains(const Hash128& key) const;
    /// \brief Stores `value` under `key` with `manifest` (the engine's provenance fields); a
    /// no-op when another writer got there first. Written in tmp/ and renamed into objects/.
    /// \param key      the output key
    /// \param value    the value to store
    /// \param type     its value type (its save writes the payload)
    /// \param manifest provenance fields; the cache adds format, key, value type, hash and files
    /// \throw std::runtime_error (std::filesystem::filesystem_error among them) on I/O failure,
    ///        or what type.save throws; the temporary folder is removed
    void store(const Hash128& key, const Value& value, const ValueType& type, nlohmann::json manifest) const;

    /// \brief The manifest of `key`'s entry, or nothing when absent or unreadable.
    /// \param key the output key
    std::optional<nlohmann::json> manifest(const Hash128& key) const;
    /// \brief Every entry's manifest plus "bytes" and "last_used" (damaged ones flagged).
    std::vector<nlohmann::json> list() const; ///< every entry's manifest plus "bytes"
    /// \brief Bytes under the cache root, all folders included.
    std::uintmax_t diskUsage() const;

    struct GcReport {
        std::size_t removedEntries = 0, removedTemps = 0;
        std::uintmax_t freedBytes = 0, keptBytes = 0;
    };
    /// \brief Removes abandoned temporary folders, then least recently used entries (by their
    /// manifest's modification time) until at most `maxBytes` remain.
    /// \param maxBytes bytes of entries to keep; 0 removes every entry
    GcReport gc(std::uintmax_t maxBytes) const;
    /// \brief Removes every entry and run record (objects/ and index/, renamed away first).
    void clear() const;

    /// \brief Remembers the key components of a node's latest run (for `soma explain`).
    /// \param pipeline   the pipeline's name
    /// \param node       the node id
    /// \param components keyComponents of the node
    /// \throw std::runtime_error when the record cannot be written (writeFileAtomically)
    void recordRun(const std::string& pipeline, const std::string& node, const nlohmann::json& components) const;
    /// \brief What recordRun stored last, or nothing.
    /// \param pipeline the pipeline's name
    /// \param node     the node id
    std::optional<nlohmann::json> lastRun(const std::string& pipeline, const std::string& node) const;

private:
    std::filesystem::path entryDir(const Hash128& key) const;
    void discard(const std::filesystem::path& entry) const;
    std::filesystem::path root_;
};

/// Thread-safe LRU of values, bounded by their byteSize().
class MemoryCache {
public:
    /// \param budgetBytes the most bytes (Value::byteSize) held at once; 0 holds nothing
    explicit MemoryCache(std::size_t budgetBytes) : budget_(budgetBytes) {}
    /// \brief The value under `key` (now the most recently used), or null.
    /// \param key the output key
    ValuePtr get(const Hash128& key);
    /// \brief Holds `value` under `key`, evicting the least recently used past the budget; a
    /// value larger than the whole budget is not held.
    /// \param key   the output key
    /// \param value a non-null value
    void put(const Hash128& key, ValuePtr value);
    /// \brief Bytes held now.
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
