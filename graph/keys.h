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
    std::map<std::string, Hash128> outputs;     ///< per output port
    std::map<std::string, std::string> params;  ///< canonical text of every parameter
    std::map<std::string, Hash128> files;       ///< path parameter -> content hash
    std::map<std::string, Hash128> inputs;      ///< input port -> upstream output key
};

/// Content hashes of files, remembered by (path, size, mtime) so unchanged files are not reread.
class FileHashes {
public:
    explicit FileHashes(std::filesystem::path store = {}); ///< empty: remember nothing on disk
    Hash128 hash(const std::filesystem::path& file);      ///< throws std::runtime_error naming the file
    void save() const;                                     ///< atomically, when a store is set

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
std::string cacheSalt(const std::string& salts, const std::string& type);

/// Keys of every node; throws PipelineError when a file parameter cannot be read. With
/// SOMA_CACHE_SALT set, the salted nodes (and so everything downstream of them) get new keys:
/// an experiment on a node's code caches apart without spending its version number.
std::map<std::string, NodeKey> computeKeys(const Pipeline& pipeline, FileHashes& files);

} // namespace soma::graph
