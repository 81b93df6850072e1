// Wavefront OBJ reader: v (optionally with w or an r g b colour), f with v, v/vt, v/vt/vn and
// v//vn corners, negative (relative) indices, polygons fan-triangulated, g/o groups. vt and vn
// data are ignored (their indices are still checked). Our own parser: OpenMesh's OBJ reader
// reports success on truncated files (docs/platform.md).

#include "io/parse_util.h"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <set>

namespace soma::io::detail {
namespace {

struct ObjState {
    ObjState(const std::string& p, const std::vector<std::string>& w)
        : path(p), wanted(w), currentGroupWanted(w.empty() || std::count(w.begin(), w.end(), "default")) {}

    const std::string& path;
    const std::vector<std::string>& wanted; ///< groups to keep; empty keeps every face
    ParsedMesh parsed;
    std::vector<float> colourGray;
    std::size_t colouredVertices = 0;
    std::int64_t texCoords = 0, normals = 0;
    std::set<std::string> groupsSeen;
    bool sawGroup = false;
    bool currentGroupWanted;
    std::vector<std::string_view> tokens;
    std::vector<std::uint32_t> corners;
};

void readVertex(ObjState& s, std::size_t line) {
    const std::size_t numbers = s.tokens.size() - 1;
    if (numbers != 3 && numbers != 4 && numbers != 6)
        failAt(s.path, line,
               fmt::format("vertex {}: expected 3 coordinates (optionally w or r g b), "
                           "found {} values",
                           s.parsed.mesh.positions.size() + 1, numbers));
    double v[6] = {0, 0, 0, 0, 0, 0};
    for (std::size_t i = 0; i < numbers; ++i) {
        const auto value = parseDouble(s.tokens[i + 1]);
        if (!value)
            failAt(s.path, line,
                   fmt::format("vertex {}: expected a number, found {}", s.parsed.mesh.positions.size() + 1,
                               describeToken(s.tokens[i + 1])));
        v[i] = *value;
    }
    s.parsed.mesh.positions.push_back({static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])});
    s.parsed.vertexLines.push_back(static_cast<std::uint32_t>(line));
    s.colourGray.push_back(numbers == 6 ? static_cast<float>(grayFromRgb(v[3], v[4], v[5])) : 0.0f);
    if (numbers == 6) ++s.colouredVertices;
}

/// Turns a 1-based or negative (relative to the end so far) OBJ index into a 0-based one.
std::int64_t resolveIndex(std::string_view token, std::int64_t defined, const char* what, const char* plural,
                          const ObjState& s, std::size_t line) {
    const auto index = parseInteger(token);
    if (!index) failAt(s.path, line, fmt::format("face: expected a {} index, found {}", what, describeToken(token)));
    if (*index == 0) failAt(s.path, line, fmt::format("face {} index 0 is invalid (OBJ counts from 1)", what));
    const std::int64_t resolved = *index > 0 ? *index - 1 : defined + *index;
    if (resolved < 0 || resolved >= defined)
        failAt(s.path, line,
               fmt::format("face {} index {} out of range ({} {} defined before this line)", what, *index, defined,
                           plural));
    return resolved;
}

/// One corner: "v", "v/vt", "v/vt/vn" or "v//vn".
std::uint32_t readCorner(std::string_view token, const ObjState& s, std::size_t line) {
    std::string_view parts[3];
    std::size_t count = 0;
    while (true) {
        const std::size_t slash = token.find('/');
        if (count == 3) failAt(s.path, line, fmt::format("face: malformed corner {}", describeToken(token)));
        parts[count++] = token.substr(0, slash);
        if (slash == std::string_view::npos) break;
        token.remove_prefix(slash + 1);
    }
    const auto vertex = resolveIndex(parts[0], static_cast<std::int64_t>(s.parsed.mesh.positions.size()), "vertex",
                                     "vertices", s, line);
    if (count > 1 && !parts[1].empty())
        (void)resolveIndex(parts[1], s.texCoords, "texture", "texture coordinates", s, line);
    if (count > 2) (void)resolveIndex(parts[2], s.normals, "normal", "normals", s, line);
    return static_cast<std::uint32_t>(vertex);
}

void readFace(ObjState& s, std::size_t line) {
    if (s.tokens.size() < 4)
        failAt(s.path, line, fmt::format("face has {} vertices, a face needs at least 3", s.tokens.size() - 1));
    s.corners.clear();
    for (std::size_t i = 1; i < s.tokens.size(); ++i) s.corners.push_back(readCorner(s.tokens[i], s, line));
    if (!s.sawGroup) s.groupsSeen.insert("default"); // faces before any g line
    if (!s.currentGroupWanted) return;
    for (std::size_t k = 1; k + 1 < s.corners.size(); ++k)
        s.parsed.mesh.triangles.push_back({s.corners[0], s.corners[k], s.corners[k + 1]});
}

/// `g a b` puts the following faces in groups a and b; `o name` is treated as a group too.
void readGroup(ObjState& s) {
    s.sawGroup = true;
    s.currentGroupWanted = s.wanted.empty();
    if (s.tokens.size() == 1) s.tokens.push_back("default");
    for (std::size_t i = 1; i < s.tokens.size(); ++i) {
        const std::string name(s.tokens[i]);
        s.groupsSeen.insert(name);
        if (std::find(s.wanted.begin(), s.wanted.end(), name) != s.wanted.end()) s.currentGroupWanted = true;
    }
}

void keepWantedGroups(ObjState& s) {
    for (const std::string& name : s.wanted) {
        if (s.groupsSeen.count(name)) continue;
        std::string known;
        for (const std::string& g : s.groupsSeen) known += (known.empty() ? "" : ", ") + g;
        fail(s.path, fmt::format("no group '{}' (groups in the file: {})", name, known.empty() ? "none" : known));
    }
    Mesh& mesh = s.parsed.mesh;
    std::vector<bool> referenced(mesh.positions.size(), false);
    for (const Triangle& t : mesh.triangles)
        for (std::uint32_t v : t) referenced[v] = true;
    keepVertices(mesh, referenced, &s.parsed.vertexLines);
    if (mesh.triangles.empty()) fail(s.path, "the selected groups contain no faces");
}

} // namespace

ParsedMesh readObj(std::string_view bytes, const std::string& path, const std::vector<std::string>& groups) {
    ObjState s(path, groups);
    TextCursor cursor(bytes);
    while (true) {
        const std::size_t line = cursor.lineNumber();
        const auto text = cursor.line();
        if (!text) break;
        splitTokens(text->substr(0, text->find('#')), s.tokens);
        if (s.tokens.empty()) continue;
        const std::string_view keyword = s.tokens[0];
        if (keyword == "v")
            readVertex(s, line);
        else if (keyword == "vt")
            ++s.texCoords;
        else if (keyword == "vn")
            ++s.normals;
        else if (keyword == "f")
            readFace(s, line);
        else if (keyword == "g" || keyword == "o")
            readGroup(s);
        // Anything else (usemtl, mtllib, s, l, p, ...) carries nothing a Mesh holds.
    }
    // Colours are kept only when every vertex has one: a partial gray channel would be invented data.
    if (s.colouredVertices > 0 && s.colouredVertices == s.parsed.mesh.positions.size())
        s.parsed.mesh.gray = std::move(s.colourGray);
    if (!groups.empty()) keepWantedGroups(s);
    return std::move(s.parsed);
}

} // namespace soma::io::detail
