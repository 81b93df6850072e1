// STL reader, ASCII and binary. Our own parser: OpenMesh's STL reader reports success on
// truncated files (docs/platform.md). STL stores three corners per triangle; identical corners
// (bit for bit, with -0 taken as 0) are welded into one vertex so the mesh is indexed.

#include "io/parse_util.h"

#include <spdlog/fmt/fmt.h>

#include <unordered_map>

namespace soma::io::detail {
namespace {

class Welder {
public:
    explicit Welder(Mesh& mesh) : mesh_(mesh) {}
    std::uint32_t vertex(Vec3f p) {
        for (float& c : p)
            if (c == 0.0f) c = 0.0f; // -0 and +0 are the same point
        const auto [it, inserted] = index_.try_emplace(key(p), static_cast<std::uint32_t>(mesh_.positions.size()));
        if (inserted) mesh_.positions.push_back(p);
        return it->second;
    }
    void reserve(std::size_t triangles) { index_.reserve(triangles / 2), mesh_.triangles.reserve(triangles); }

private:
    struct Key {
        std::uint32_t bits[3];
        bool operator==(const Key& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
    };
    struct KeyHash {
        std::size_t operator()(const Key& k) const {
            std::uint64_t h = 1469598103934665603ull; // FNV-1a over the 12 bytes
            for (std::uint32_t b : k.bits) h = (h ^ b) * 1099511628211ull;
            return static_cast<std::size_t>(h ^ (h >> 29));
        }
    };
    static Key key(const Vec3f& p) {
        Key k;
        std::memcpy(k.bits, p.data(), sizeof k.bits);
        return k;
    }
    Mesh& mesh_;
    std::unordered_map<Key, std::uint32_t, KeyHash> index_;
};

constexpr std::size_t binaryHeaderBytes = 84, binaryTriangleBytes = 50;

ParsedMesh readBinaryStl(std::string_view bytes, const std::string& path) {
    if (bytes.size() < binaryHeaderBytes)
        fail(path, fmt::format("binary STL needs an 84-byte header, file has {} bytes", bytes.size()));
    ByteReader reader(bytes.substr(80), false);
    const std::uint64_t triangles = reader.get<std::uint32_t>();
    const std::uint64_t expected = binaryHeaderBytes + binaryTriangleBytes * triangles;
    if (expected != bytes.size())
        fail(path, fmt::format("binary STL declares {} triangles ({} bytes) but file has {} bytes", triangles, expected,
                               bytes.size()));
    ParsedMesh parsed;
    Welder welder(parsed.mesh);
    welder.reserve(static_cast<std::size_t>(triangles));
    for (std::uint64_t t = 0; t < triangles; ++t) {
        reader.skip(12); // the facet normal: recomputed by whoever needs it
        Triangle triangle{};
        for (std::uint32_t& corner : triangle) {
            const float x = reader.get<float>(), y = reader.get<float>(), z = reader.get<float>();
            corner = welder.vertex({x, y, z});
        }
        reader.skip(2); // attribute byte count
        parsed.mesh.triangles.push_back(triangle);
    }
    return parsed;
}

struct AsciiStl {
    const std::string& path;
    TextCursor cursor;
    ParsedMesh parsed;
    Welder welder{parsed.mesh};
    std::size_t facet = 0;

    void expect(std::string_view keyword) {
        const auto token = cursor.token();
        if (!token || *token != keyword)
            failAt(path, cursor.lineNumber(),
                   fmt::format("facet {}: expected '{}', found {}", facet, keyword, describeToken(token)));
    }
    double number(const char* what) {
        const auto token = cursor.token();
        const auto value = token ? parseDouble(*token) : std::nullopt;
        if (!value)
            failAt(path, cursor.lineNumber(),
                   fmt::format("facet {}: expected 3 {} coordinates, found {}", facet, what, describeToken(token)));
        return *value;
    }
    void readFacet() {
        expect("normal");
        for (int i = 0; i < 3; ++i) (void)number("normal");
        expect("outer"), expect("loop");
        Triangle triangle{};
        for (std::uint32_t& corner : triangle) {
            expect("vertex");
            const double x = number("vertex"), y = number("vertex"), z = number("vertex");
            corner = welder.vertex({float(x), float(y), float(z)});
            if (parsed.vertexLines.size() < parsed.mesh.positions.size()) // a new vertex
                parsed.vertexLines.push_back(static_cast<std::uint32_t>(cursor.lineNumber()));
        }
        expect("endloop"), expect("endfacet");
        parsed.mesh.triangles.push_back(triangle);
        ++facet;
    }
    /// "solid NAME" ... "endsolid NAME"; several solids may follow one another.
    void readSolids() {
        while (const auto token = cursor.token()) {
            if (*token != "solid")
                failAt(path, cursor.lineNumber(), fmt::format("expected 'solid', found {}", describeToken(token)));
            cursor.skipLine(); // the solid's name
            while (true) {
                const auto keyword = cursor.token();
                if (keyword && *keyword == "endsolid") break;
                if (!keyword || *keyword != "facet")
                    failAt(path, cursor.lineNumber(),
                           fmt::format("facet {}: expected 'facet' or 'endsolid', "
                                       "found {}",
                                       facet, describeToken(keyword)));
                readFacet();
            }
            cursor.skipLine();
        }
    }
};

/// Starts with "solid" and has no NUL byte early on (binary floats nearly always have one),
/// so a truncated binary file whose header says "solid" still gets the size error.
bool looksLikeAscii(std::string_view bytes) {
    TextCursor cursor(bytes);
    const auto first = cursor.token();
    return first && *first == "solid" && bytes.substr(0, 4096).find('\0') == std::string_view::npos;
}

} // namespace

ParsedMesh readStl(std::string_view bytes, const std::string& path) {
    // Many binary files start with "solid" too; a size that matches the declared triangle count
    // is the better witness of a binary file.
    if (bytes.size() >= binaryHeaderBytes) {
        ByteReader reader(bytes.substr(80, 4), false);
        const std::uint32_t declared = reader.get<std::uint32_t>();
        if (binaryHeaderBytes + binaryTriangleBytes * std::uint64_t{declared} == bytes.size())
            return readBinaryStl(bytes, path);
    }
    if (!looksLikeAscii(bytes)) return readBinaryStl(bytes, path);
    AsciiStl reader{path, TextCursor(bytes), {}};
    reader.readSolids();
    if (reader.parsed.mesh.triangles.empty()) fail(path, "ASCII STL has no facets");
    return std::move(reader.parsed);
}

} // namespace soma::io::detail
