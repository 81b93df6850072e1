#pragma once
/// \file keys.h
/// \brief Cache keys: computed for the whole pipeline before any work is done.
///
/// key(node) = H(cache format, node type, algorithm version, canonical resolved parameters,
///               content hashes of files it reads, keys of its inputs)
/// key(node.port) = H(key(node), port)
/// So editing one parameter changes the keys of that node and of everything downstream only.

#include "graph/hash.h"
#include "graph/pipeline.h"

#include <filesystem>
#include <map>
#include <mutex>
#include <string>

namespace soma::graph {

constexpr std::uint64_t kCacheFormatVersion = 1;

struct NodeKey {
    Hash128 node;
    std::map<std::string, Hash128> outputs;    ///< per output port
    std::map<std::string, std::string> params; ///< canonical text of every parameter
    std::map<std::string, Hash128> files;      ///< path parameter -> content hash
    std::map<std::string, Hash128> inputs;     ///< input port -> upstream output key
};

/// Content hashes of files, remembered by (path, size, mtime) so unchanged files are not reread.
class FileHashes {
public:
    /// \brief Reads the remembered hashes from `store`; an unreadable store is ignored.
    /// \param store the JSON file (the cache's files.json); empty: remember nothing on disk
    explicit FileHashes(std::filesystem::path store = {}); ///< empty: remember nothing on disk
    /// \brief The file's content hash, reread only when its size or mtime changed. Thread-safe.
    /// \param file a path; symbolic links are resolved
    /// \throw std::runtime_error naming the file when it is missing or cannot be read
    Hash128 hash(const std::filesystem::path& file); ///< throws std::runtime_error naming the file
    /// \brief Writes the hashes to the store, atomically; nothing without a store.
    /// \throw std::runtime_error when the store cannot be written
    void save() const; ///< atomically, when a store is set

private:
    struct Entry {
        std::uintmax_t size;
        std::int64_t mtime;
        Hash128 hash;
    };
    std::filesystem::path store_;
    std::map<std::string, Entry> entries_;
    mutable std::mutex mutex_;
};

/// The part of `salts` (SOMA_CACHE_SALT's syntax: comma-separated entries, `TYPE=TEXT` for the
/// nodes of one type, a bare `TEXT` for every node) that applies to nodes of `type`; "" if none.
/// \param salts the variable's value; "" for none
/// \param type  a node type name
std::string cacheSalt(const std::string& salts, const std::string& type);

/// \brief Keys of every node. With SOMA_CACHE_SALT set, the salted nodes (and so everything
/// downstream of them) get new keys: an experiment on a node's code caches apart without spending
/// its version number.
/// \param pipeline a loaded pipeline
/// \param files    hashes the path parameters' files
/// \return node id -> key
/// \throw PipelineError listing every file parameter that cannot be read
std::map<std::string, NodeKey> computeKeys(const Pipeline& pipeline, FileHashes& files);

} // namespace soma::graph
