// OFF reader (OFF, COFF, NOFF, CNOFF, STOFF and combinations; ASCII only). Our own parser:
// OpenMesh's OFF reader reports success on truncated files (docs/platform.md), so every count in
// the header is checked against what the file holds.

#include "io/parse_util.h"

#include <spdlog/fmt/fmt.h>

#include <algorithm>

namespace soma::io::detail {
namespace {

struct OffLayout {
    bool textures = false, colours = false, normals = false;
};

/// Non-empty lines with '#' comments removed, with their numbers.
class OffLines {
public:
    explicit OffLines(std::string_view text) : cursor_(text) {}
    bool next(std::vector<std::string_view>& tokens) {
        while (true) {
            line_ = cursor_.lineNumber();
            const auto text = cursor_.line();
            if (!text) return false;
            splitTokens(text->substr(0, text->find('#')), tokens);
            if (!tokens.empty()) return true;
        }
    }
    std::size_t line() const { return line_; }
    std::size_t remaining() const { return cursor_.remaining(); }

private:
    TextCursor cursor_;
    std::size_t line_ = 0;
};

OffLayout parseKeyword(std::string_view keyword, const std::string& path, std::size_t line) {
    OffLayout layout;
    const std::size_t suffix = keyword.size() >= 3 ? keyword.size() - 3 : 0;
    if (keyword.size() < 3 || keyword.substr(suffix) != "OFF")
        failAt(path, line,
               fmt::format("not an OFF file (expected OFF, COFF or NOFF, found {})", describeToken(keyword)));
    std::string_view prefix = keyword.substr(0, suffix);
    if (prefix.substr(0, 2) == "ST") layout.textures = true, prefix.remove_prefix(2);
    if (!prefix.empty() && prefix[0] == 'C') layout.colours = true, prefix.remove_prefix(1);
    if (!prefix.empty() && prefix[0] == 'N') layout.normals = true, prefix.remove_prefix(1);
    if (!prefix.empty() && prefix[0] == 'C' && !layout.colours) layout.colours = true, prefix.remove_prefix(1);
    if (!prefix.empty()) failAt(path, line, fmt::format("unsupported OFF variant {}", describeToken(keyword)));
    return layout;
}

std::int64_t parseCount(std::string_view token, const char* what, const std::string& path, std::size_t line) {
    const auto value = parseInteger(token);
    if (!value || *value < 0)
        failAt(path, line, fmt::format("expected the {} count, found {}", what, describeToken(token)));
    return *value;
}

struct OffReader {
    const std::string& path;
    OffLines lines;
    std::vector<std::string_view> tokens;
    ParsedMesh parsed;
    std::vector<std::array<double, 3>> rgb;

    void readVertex(std::int64_t index, const OffLayout& layout) {
        if (!lines.next(tokens)) fail(path, fmt::format("vertex {}: expected 3 coordinates, found end of file", index));
        const std::size_t fixed = 3 + (layout.normals ? 3 : 0) + (layout.textures ? 2 : 0);
        const std::size_t colourValues = tokens.size() >= fixed ? tokens.size() - fixed : 0;
        const bool colourOk = layout.colours ? colourValues == 3 || colourValues == 4 : colourValues == 0;
        if (tokens.size() < fixed || !colourOk)
            failAt(path, lines.line(),
                   fmt::format("vertex {}: expected {} values, found {}", index, fixed + (layout.colours ? 3 : 0),
                               tokens.size()));
        double v[12];
        for (std::size_t i = 0; i < tokens.size(); ++i) {
            const auto value = parseDouble(tokens[i]);
            if (!value)
                failAt(path, lines.line(),
                       fmt::format("vertex {}: expected a number, found {}", index, describeToken(tokens[i])));
            v[i] = *value;
        }
        Mesh& mesh = parsed.mesh;
        mesh.positions.push_back({float(v[0]), float(v[1]), float(v[2])});
        parsed.vertexLines.push_back(static_cast<std::uint32_t>(lines.line()));
        if (layout.normals) mesh.normals.push_back({float(v[3]), float(v[4]), float(v[5])});
        const std::size_t c = layout.normals ? 6 : 3;
        if (layout.colours) rgb.push_back({v[c], v[c + 1], v[c + 2]});
    }

    void readFace(std::int64_t index, std::int64_t vertexCount) {
        if (!lines.next(tokens))
            fail(path, fmt::format("face {}: expected a vertex count and indices, found end of file", index));
        const auto corners = parseInteger(tokens[0]);
        if (!corners || *corners < 3 || static_cast<std::size_t>(*corners) > tokens.size() - 1)
            failAt(path, lines.line(),
                   fmt::format("face {}: expected at least 3 vertex indices after "
                               "the count {}",
                               index, describeToken(tokens[0])));
        std::uint32_t first = 0, previous = 0;
        for (std::int64_t k = 0; k < *corners; ++k) {
            const auto vertex = parseInteger(tokens[k + 1]);
            if (!vertex || *vertex < 0 || *vertex >= vertexCount)
                failAt(path, lines.line(),
                       fmt::format("face {}: index {} out of range (file has {} vertices)", index,
                                   describeToken(tokens[k + 1]), vertexCount));
            const auto v = static_cast<std::uint32_t>(*vertex);
            if (k == 0)
                first = v;
            else if (k >= 2)
                parsed.mesh.triangles.push_back({first, previous, v}); // fan
            previous = v;
        }
        // Values after the indices are a face colour, which a Mesh does not hold.
    }

    /// Colours may be 0-255 integers or 0-1 floats; the largest value in the file decides.
    void colourToGray() {
        if (rgb.empty()) return;
        double largest = 0;
        for (const auto& c : rgb) largest = std::max({largest, c[0], c[1], c[2]});
        const double scale = largest > 1.0 ? 255.0 : 1.0;
        for (const auto& c : rgb) parsed.mesh.gray.push_back(float(grayFromRgb(c[0], c[1], c[2]) / scale));
    }
};

} // namespace

ParsedMesh readOff(std::string_view bytes, const std::string& path) {
    OffReader reader{path, OffLines(bytes), {}, {}, {}};
    if (!reader.lines.next(reader.tokens)) fail(path, "no OFF header");
    const OffLayout layout = parseKeyword(reader.tokens[0], path, reader.lines.line());
    std::vector<std::string_view> counts(reader.tokens.begin() + 1, reader.tokens.end());
    if (counts.empty()) {
        if (!reader.lines.next(reader.tokens)) fail(path, "expected vertex and face counts, found end of file");
        counts = reader.tokens;
    }
    if (counts.size() < 2 || counts.size() > 3)
        failAt(path, reader.lines.line(), "expected 'VERTICES FACES [EDGES]' counts");
    const std::int64_t vertexCount = parseCount(counts[0], "vertex", path, reader.lines.line());
    const std::int64_t faceCount = parseCount(counts[1], "face", path, reader.lines.line());
    if (vertexCount > std::int64_t{0xffffffff})
        fail(path, fmt::format("header declares {} vertices, more than 32-bit indices allow", vertexCount));

    constexpr std::size_t minVertexBytes = 6, minFaceBytes = 8; // "0 0 0\n", "3 0 1 2\n"
    reader.parsed.mesh.positions.reserve(cappedReserve(vertexCount, reader.lines.remaining(), minVertexBytes));
    reader.parsed.mesh.triangles.reserve(cappedReserve(faceCount, reader.lines.remaining(), minFaceBytes));
    for (std::int64_t i = 0; i < vertexCount; ++i) reader.readVertex(i, layout);
    for (std::int64_t i = 0; i < faceCount; ++i) reader.readFace(i, vertexCount);
    if (reader.lines.next(reader.tokens))
        failAt(path, reader.lines.line(),
               fmt::format("unexpected {} after the last face (the header "
                           "declares {} vertices and {} faces)",
                           describeToken(reader.tokens[0]), vertexCount, faceCount));
    reader.colourToGray();
    return std::move(reader.parsed);
}

} // namespace soma::io::detail
