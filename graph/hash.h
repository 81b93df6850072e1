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
    /// \brief Parses hex() text.
    /// \param text 32 lowercase hex digits
    /// \param out  receives the hash (partly written on failure)
    /// \return false for any other text
    static bool fromHex(std::string_view text, Hash128& out);
    /// \brief True for the zero hash (no hash computed).
    bool isZero() const { return high == 0 && low == 0; }
    friend bool operator==(const Hash128& a, const Hash128& b) { return a.high == b.high && a.low == b.low; }
    friend bool operator!=(const Hash128& a, const Hash128& b) { return !(a == b); }
    friend bool operator<(const Hash128& a, const Hash128& b) {
        return a.high != b.high ? a.high < b.high : a.low < b.low;
    }
};

/// Streaming hasher (XXH3, 128 bits). Every text field is length-prefixed and numbers are a
/// fixed 8 bytes, so ("ab","c") and ("a","bc") differ.
class Hasher {
public:
    /// \throw std::bad_alloc when XXH3's state cannot be allocated
    Hasher();
    ~Hasher();
    Hasher(const Hasher&) = delete;
    Hasher& operator=(const Hasher&) = delete;

    Hasher& bytes(const void* data, std::size_t size); ///< raw bytes, no length prefix
    /// \brief Adds `text` after its length (8 bytes).
    /// \param text any bytes
    Hasher& field(std::string_view text);
    /// \brief Adds the value's 8 bytes (host byte order).
    /// \param value any number
    Hasher& field(std::uint64_t value);
    /// \brief Adds high, then low.
    /// \param value a hash
    Hasher& field(const Hash128& value);
    /// \brief The hash of everything added so far (more may be added after).
    Hash128 digest() const;

private:
    void* state_;
};

/// \brief XXH3-128 of raw bytes (no length prefix).
/// \param data the bytes
/// \param size how many
Hash128 hashBytes(const void* data, std::size_t size);
/// \brief Hashes a file's bytes (as hashBytes of its content).
/// \param path the file
/// \throw std::runtime_error naming the file when it cannot be opened or read
Hash128 hashFile(const std::filesystem::path& path);

} // namespace soma::graph
