#pragma once
/// \file parse_util.h
/// \brief Internal helpers shared by every reader: error formatting, a text cursor that tracks
/// line numbers, number parsing, and a bounds-checked endian-aware byte reader. Not installed.

#include "io/mesh_io.h"

#include <cstdint>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace soma::io::detail {

/// \brief Throws "path: what". Every reader error goes through here so messages start with the
/// file.
/// \param path names the file
/// \param what what is wrong
/// \throw MeshIoError always
[[noreturn]] void fail(const std::string& path, const std::string& what);
/// \brief Throws "path:line: what", for text formats where the line is the most useful locator.
/// \param path names the file
/// \param line 1-based line
/// \param what what is wrong
/// \throw MeshIoError always
[[noreturn]] void failAt(const std::string& path, std::size_t line, const std::string& what);

/// What a reader hands back before the common post-processing (non-finite handling, units).
struct ParsedMesh {
    Mesh mesh;
    std::vector<std::uint32_t> vertexLines; ///< text formats: source line of each vertex
};

/// \brief Quoted, shortened token for messages (40 characters at most, unprintable bytes as
/// '?'), or "end of file" when absent.
/// \param token the token read, or nothing at the end of the input
std::string describeToken(std::optional<std::string_view> token);

/// \brief The whole token as a double (std::from_chars, a leading '+' allowed).
/// \param token the text
/// \return nothing unless all of the token is one number
std::optional<double> parseDouble(std::string_view token);
/// \brief The whole token as a 64-bit integer (std::from_chars, a leading '+' allowed).
/// \param token the text
/// \return nothing unless all of the token is one integer in range
std::optional<std::int64_t> parseInteger(std::string_view token);

/// \brief Splits one line on white space (spaces, tabs, \r, \f, \v) into `out` (reused to
/// avoid an allocation per line).
/// \param line the line; the views in `out` point into it
/// \param out  cleared, then receives the tokens
void splitTokens(std::string_view line, std::vector<std::string_view>& out);

/// Walks text by whitespace-separated tokens or by lines, counting lines (1-based).
/// Comments (from `comment` to end of line) are skipped in token mode when comment != 0.
class TextCursor {
public:
    /// \param text    the whole text; kept by view, so it must outlive the cursor
    /// \param comment the character that starts a comment; '\0': no comments
    explicit TextCursor(std::string_view text, char comment = '\0') : text_(text), comment_(comment) {}

    /// \brief The next whitespace-separated token, or nothing at end of text.
    std::optional<std::string_view> token();
    /// The next line without its terminator (\n or \r\n), or nothing at end of text.
    std::optional<std::string_view> line();
    /// Skips the remainder of the current line.
    void skipLine() { (void)line(); }
    /// \brief True when only white space (and comments) is left; skips it.
    bool atEnd() {
        skipSpace();
        return pos_ >= text_.size();
    }
    /// \brief The 1-based line the cursor is on.
    std::size_t lineNumber() const { return line_; }
    /// \brief Bytes read so far.
    std::size_t offset() const { return pos_; }
    /// \brief Bytes left.
    std::size_t remaining() const { return text_.size() - pos_; }

private:
    void skipSpace();
    std::string_view text_;
    char comment_;
    std::size_t pos_ = 0;
    std::size_t line_ = 1;
};

/// Thrown by ByteReader on reading past the end; readers catch it and add the element.
struct EndOfData {};

/// Reads fixed-size values from a byte string, bounds-checked.
class ByteReader {
public:
    /// \param bytes     the data; kept by view, so it must outlive the reader
    /// \param bigEndian the data's byte order
    ByteReader(std::string_view bytes, bool bigEndian) : bytes_(bytes), bigEndian_(bigEndian) {}

    /// \brief The next sizeof(T) bytes as a T, swapped to the host's byte order.
    /// \throw EndOfData when fewer bytes are left
    template <class T>
    T get() {
        if (bytes_.size() - pos_ < sizeof(T)) throw EndOfData{};
        unsigned char raw[sizeof(T)];
        std::memcpy(raw, bytes_.data() + pos_, sizeof(T));
        pos_ += sizeof(T);
        if (bigEndian_ != hostIsBigEndian())
            for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
        T value;
        std::memcpy(&value, raw, sizeof(T));
        return value;
    }
    /// \brief Skips n bytes.
    /// \param n bytes to skip
    /// \throw EndOfData when fewer bytes are left
    void skip(std::size_t n) {
        if (bytes_.size() - pos_ < n) throw EndOfData{};
        pos_ += n;
    }
    /// \brief Bytes left.
    std::size_t remaining() const { return bytes_.size() - pos_; }

private:
    static bool hostIsBigEndian() {
        const std::uint16_t one = 1;
        unsigned char first;
        std::memcpy(&first, &one, 1);
        return first == 0;
    }
    std::string_view bytes_;
    bool bigEndian_;
    std::size_t pos_ = 0;
};

/// \brief Appends little-endian bytes of a value (the writers' counterpart of ByteReader).
/// \param out   the buffer to grow
/// \param value a trivially copyable value
template <class T>
void putLittleEndian(std::string& out, T value) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    if (first == 0)
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    out.append(reinterpret_cast<const char*>(raw), sizeof(T));
}

/// \brief Reservation capped by what the remaining bytes could possibly hold, so a header that
/// lies about a count of billions cannot make us allocate gigabytes.
/// \param declared        the count the header claims
/// \param remainingBytes  bytes left in the file
/// \param minBytesPerItem the fewest bytes one item takes; 0 counts as 1
/// \return min(declared, remainingBytes / minBytesPerItem)
inline std::size_t cappedReserve(std::uint64_t declared, std::size_t remainingBytes, std::size_t minBytesPerItem) {
    const std::uint64_t possible = remainingBytes / (minBytesPerItem ? minBytesPerItem : 1);
    return static_cast<std::size_t>(declared < possible ? declared : possible);
}

/// \brief Keeps the vertices with keep[i] true, renumbers triangles, drops triangles that touch
/// a removed vertex, and compacts every attribute array.
/// \param mesh        changed in place
/// \param keep        one flag per vertex
/// \param vertexLines compacted alike when not null (a text reader's vertex lines)
/// \return the number of triangles dropped
std::size_t keepVertices(Mesh& mesh, const std::vector<bool>& keep, std::vector<std::uint32_t>* vertexLines = nullptr);

/// \brief Gray level from 8-bit-style RGB (weights of ITU-R BT.601, as most scanner software
/// uses).
/// \param r red, in any scale (the result is in the same scale)
/// \param g green
/// \param b blue
inline double grayFromRgb(double r, double g, double b) { return 0.299 * r + 0.587 * g + 0.114 * b; }

// Format readers. `bytes` is the whole file; `path` only names it in messages. Each throws
// MeshIoError (through fail or failAt) for a malformed file; readObj keeps only the faces of
// `groups` (empty: all).
ParsedMesh readPly(std::string_view bytes, const std::string& path);
ParsedMesh readObj(std::string_view bytes, const std::string& path, const std::vector<std::string>& groups);
ParsedMesh readOff(std::string_view bytes, const std::string& path);
ParsedMesh readStl(std::string_view bytes, const std::string& path);
ParsedMesh readXyz(std::string_view bytes, const std::string& path);

/// Where a writer's bytes go. With a consumer, the buffer is handed on whenever it passes about
/// 1 MB, so a file is written in pieces instead of being built whole in memory first (first
/// touching those pages was most of the write time, bench_scan); without one it keeps them all.
class ByteSink {
public:
    /// \brief A sink that keeps all the bytes (take() them at the end).
    ByteSink() = default;
    /// \param consume receives each chunk of about 1 MB, and the rest at flush()
    explicit ByteSink(std::function<void(std::string_view)> consume) : consume_(std::move(consume)) {}
    /// \brief The buffer a writer appends to.
    std::string& buffer() { return buffer_; }
    /// \brief Hands the buffer on when it holds 1 MB or more (with a consumer).
    void flushIfFull() {
        if (consume_ && buffer_.size() >= kChunkBytes) flush();
    }
    /// Hands on what is left; call once the writer is done.
    void flush() {
        if (!consume_) return;
        if (!buffer_.empty()) consume_(buffer_);
        buffer_.clear();
    }
    /// \brief The bytes kept (a sink without a consumer).
    std::string take() { return std::move(buffer_); }

private:
    static constexpr std::size_t kChunkBytes = 1 << 20;
    std::function<void(std::string_view)> consume_;
    std::string buffer_;
};

// Format writers. Each checks the mesh before it emits a byte, so a mesh that cannot be
// written never touches the sink; they throw MeshIoError as writeMesh describes.
void encodePly(const Mesh& mesh, const std::string& path, ByteSink& sink);
void encodeObj(const Mesh& mesh, const std::string& path, ByteSink& sink);
void encodeStl(const Mesh& mesh, const std::string& path, ByteSink& sink);

} // namespace soma::io::detail
