#pragma once
/// \file hash.h
/// \brief 128-bit content hashes (XXH3) for cache keys and payload checksums.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace soma::graph {

struct Hash128 {
    std::uint64_t high = 0;
    std::uint64_t low = 0;

    std::string hex() const; ///< 32 lowercase hex digits
    static bool fromHex(std::string_view text, Hash128& out);
    bool isZero() const { return high == 0 && low == 0; }
    friend bool operator==(const Hash128& a, const Hash128& b) { return a.high == b.high && a.low == b.low; }
    friend bool operator!=(const Hash128& a, const Hash128& b) { return !(a == b); }
    friend bool operator<(const Hash128& a, const Hash128& b) {
        return a.high != b.high ? a.high < b.high : a.low < b.low;
    }
};

/// Streaming hasher. Every field is length-prefixed, so ("ab","c") and ("a","bc") differ.
class Hasher {
public:
    Hasher();
    ~Hasher();
    Hasher(const Hasher&) = delete;
    Hasher& operator=(const Hasher&) = delete;

    Hasher& bytes(const void* data, std::size_t size); ///< raw bytes, no length prefix
    Hasher& field(std::string_view text);
    Hasher& field(std::uint64_t value);
    Hasher& field(const Hash128& value);
    Hash128 digest() const;

private:
    void* state_;
};

Hash128 hashBytes(const void* data, std::size_t size);
/// Hashes a file's bytes; throws std::runtime_error naming the file when it cannot be read.
Hash128 hashFile(const std::filesystem::path& path);

} // namespace soma::graph
