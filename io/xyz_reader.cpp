// XYZ point clouds: one point per line, "x y z" or "x y z nx ny nz"; '#' starts a comment.
// Every point must have the same number of values, so a line cut short is caught.

#include "io/parse_util.h"

#include <spdlog/fmt/fmt.h>

namespace soma::io::detail {

ParsedMesh readXyz(std::string_view bytes, const std::string& path) {
    ParsedMesh parsed;
    Mesh& mesh = parsed.mesh;
    constexpr std::size_t minPointBytes = 6; // "0 0 0\n"
    mesh.positions.reserve(cappedReserve(bytes.size(), bytes.size(), minPointBytes));
    TextCursor cursor(bytes);
    std::vector<std::string_view> tokens;
    std::size_t valuesPerPoint = 0;
    double v[6];
    while (true) {
        const std::size_t line = cursor.lineNumber();
        const auto text = cursor.line();
        if (!text) break;
        splitTokens(text->substr(0, text->find('#')), tokens);
        if (tokens.empty()) continue;
        const std::size_t point = mesh.positions.size();
        if (valuesPerPoint == 0 && (tokens.size() == 3 || tokens.size() == 6)) valuesPerPoint = tokens.size();
        if (tokens.size() != valuesPerPoint)
            failAt(path, line,
                   fmt::format("point {}: expected {} values, found {}", point,
                               valuesPerPoint ? std::to_string(valuesPerPoint) : "3 or 6", tokens.size()));
        for (std::size_t i = 0; i < tokens.size(); ++i) {
            const auto value = parseDouble(tokens[i]);
            if (!value)
                failAt(path, line,
                       fmt::format("point {}: expected a number, found {}", point, describeToken(tokens[i])));
            v[i] = *value;
        }
        mesh.positions.push_back({float(v[0]), float(v[1]), float(v[2])});
        parsed.vertexLines.push_back(static_cast<std::uint32_t>(line));
        if (valuesPerPoint == 6) mesh.normals.push_back({float(v[3]), float(v[4]), float(v[5])});
    }
    return parsed;
}

} // namespace soma::io::detail
