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

/// "path: what". Every reader error goes through here so messages start with the file.
[[noreturn]] void fail(const std::string& path, const std::string& what);
/// "path:line: what", for text formats where the line is the most useful locator.
[[noreturn]] void failAt(const std::string& path, std::size_t line, const std::string& what);

/// What a reader hands back before the common post-processing (non-finite handling, units).
struct ParsedMesh {
    Mesh mesh;
    std::vector<std::uint32_t> vertexLines; ///< text formats: source line of each vertex
};

/// Quoted, shortened token for messages, or "end of file" when absent.
std::string describeToken(std::optional<std::string_view> token);

std::optional<double> parseDouble(std::string_view token);
std::optional<std::int64_t> parseInteger(std::string_view token);

/// Splits one line on spaces and tabs into `out` (reused to avoid an allocation per line).
void splitTokens(std::string_view line, std::vector<std::string_view>& out);

/// Walks text by whitespace-separated tokens or by lines, counting lines (1-based).
/// Comments (from `comment` to end of line) are skipped in token mode when comment != 0.
class TextCursor {
public:
    explicit TextCursor(std::string_view text, char comment = '\0')
        : text_(text), comment_(comment) {}

    std::optional<std::string_view> token();
    /// The next line without its terminator (\n or \r\n), or nothing at end of text.
    std::optional<std::string_view> line();
    /// Skips the remainder of the current line.
    void skipLine() { (void)line(); }
    bool atEnd() { skipSpace(); return pos_ >= text_.size(); }
    std::size_t lineNumber() const { return line_; }
    std::size_t offset() const { return pos_; }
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

class ByteReader {
public:
    ByteReader(std::string_view bytes, bool bigEndian) : bytes_(bytes), bigEndian_(bigEndian) {}

    template <class T> T get() {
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
    void skip(std::size_t n) {
        if (bytes_.size() - pos_ < n) throw EndOfData{};
        pos_ += n;
    }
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

/// Appends little-endian bytes of a value (the writers' counterpart of ByteReader).
template <class T> void putLittleEndian(std::string& out, T value) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    if (first == 0)
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    out.append(reinterpret_cast<const char*>(raw), sizeof(T));
}

/// Reservation capped by what the remaining bytes could possibly hold, so a header that lies
/// about a count of billions cannot make us allocate gigabytes.
inline std::size_t cappedReserve(std::uint64_t declared, std::size_t remainingBytes,
                                 std::size_t minBytesPerItem) {
    const std::uint64_t possible = remainingBytes / (minBytesPerItem ? minBytesPerItem : 1);
    return static_cast<std::size_t>(declared < possible ? declared : possible);
}

/// Keeps the vertices with keep[i] true, renumbers triangles, drops triangles that touch a
/// removed vertex, and compacts every attribute array. Returns the number of triangles dropped.
std::size_t keepVertices(Mesh& mesh, const std::vector<bool>& keep,
                         std::vector<std::uint32_t>* vertexLines = nullptr);

/// Gray level from 8-bit-style RGB (weights of ITU-R BT.601, as most scanner software uses).
inline double grayFromRgb(double r, double g, double b) { return 0.299 * r + 0.587 * g + 0.114 * b; }

// Format readers. `bytes` is the whole file; `path` only names it in messages.
ParsedMesh readPly(std::string_view bytes, const std::string& path);
ParsedMesh readObj(std::string_view bytes, const std::string& path,
                   const std::vector<std::string>& groups);
ParsedMesh readOff(std::string_view bytes, const std::string& path);
ParsedMesh readStl(std::string_view bytes, const std::string& path);
ParsedMesh readXyz(std::string_view bytes, const std::string& path);

/// Where a writer's bytes go. With a consumer, the buffer is handed on whenever it passes about
/// 1 MB, so a file is written in pieces instead of being built whole in memory first (first
/// touching those pages was most of the write time, bench_scan); without one it keeps them all.
class ByteSink {
public:
    ByteSink() = default;
    explicit ByteSink(std::function<void(std::string_view)> consume) : consume_(std::move(consume)) {}
    std::string& buffer() { return buffer_; }
    void flushIfFull() {
        if (consume_ && buffer_.size() >= kChunkBytes) flush();
    }
    /// Hands on what is left; call once the writer is done.
    void flush() {
        if (!consume_) return;
        if (!buffer_.empty()) consume_(buffer_);
        buffer_.clear();
    }
    std::string take() { return std::move(buffer_); }

private:
    static constexpr std::size_t kChunkBytes = 1 << 20;
    std::function<void(std::string_view)> consume_;
    std::string buffer_;
};

// Format writers. Each checks the mesh before it emits a byte, so a mesh that cannot be
// written never touches the sink.
void encodePly(const Mesh& mesh, const std::string& path, ByteSink& sink);
void encodeObj(const Mesh& mesh, const std::string& path, ByteSink& sink);
void encodeStl(const Mesh& mesh, const std::string& path, ByteSink& sink);

} // namespace soma::io::detail
