#include "io/parse_util.h"

#include <spdlog/fmt/fmt.h>

#include <charconv>

namespace soma::io::detail {

void fail(const std::string& path, const std::string& what) { throw MeshIoError(path + ": " + what); }

void failAt(const std::string& path, std::size_t line, const std::string& what) {
    throw MeshIoError(fmt::format("{}:{}: {}", path, line, what));
}

std::string describeToken(std::optional<std::string_view> token) {
    if (!token) return "end of file";
    constexpr std::size_t maxShown = 40;
    std::string shown(token->substr(0, maxShown));
    for (char& c : shown)
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
    return "'" + shown + (token->size() > maxShown ? "...'" : "'");
}

std::optional<double> parseDouble(std::string_view token) {
    // from_chars rejects a leading '+', which some exporters write.
    if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
    double value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
    return value;
}

std::optional<std::int64_t> parseInteger(std::string_view token) {
    if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
    std::int64_t value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
    return value;
}

static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

void splitTokens(std::string_view line, std::vector<std::string_view>& out) {
    out.clear();
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && isSpace(line[i])) ++i;
        const std::size_t start = i;
        while (i < line.size() && !isSpace(line[i])) ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
    }
}

void TextCursor::skipSpace() {
    while (pos_ < text_.size()) {
        const char c = text_[pos_];
        if (c == '\n') {
            ++line_;
            ++pos_;
        } else if (isSpace(c)) {
            ++pos_;
        } else if (comment_ != '\0' && c == comment_) {
            while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
        } else {
            return;
        }
    }
}

std::optional<std::string_view> TextCursor::token() {
    skipSpace();
    if (pos_ >= text_.size()) return std::nullopt;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !isSpace(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    return text_.substr(start, pos_ - start);
}

std::optional<std::string_view> TextCursor::line() {
    if (pos_ >= text_.size()) return std::nullopt;
    const std::size_t newline = text_.find('\n', pos_);
    const std::size_t end = newline == std::string_view::npos ? text_.size() : newline;
    std::string_view result = text_.substr(pos_, end - pos_);
    if (!result.empty() && result.back() == '\r') result.remove_suffix(1);
    pos_ = newline == std::string_view::npos ? text_.size() : newline + 1;
    if (newline != std::string_view::npos) ++line_;
    return result;
}

template <class T>
static void compact(std::vector<T>& values, const std::vector<bool>& keep) {
    if (values.empty()) return;
    std::size_t out = 0;
    for (std::size_t i = 0; i < values.size(); ++i)
        if (keep[i]) values[out++] = values[i];
    values.resize(out);
}

std::size_t keepVertices(Mesh& mesh, const std::vector<bool>& keep, std::vector<std::uint32_t>* vertexLines) {
    constexpr auto removed = static_cast<std::uint32_t>(-1);
    std::vector<std::uint32_t> newIndex(mesh.positions.size(), removed);
    std::uint32_t next = 0;
    for (std::size_t i = 0; i < newIndex.size(); ++i)
        if (keep[i]) newIndex[i] = next++;

    std::size_t out = 0;
    for (const Triangle& t : mesh.triangles) {
        const Triangle mapped{newIndex[t[0]], newIndex[t[1]], newIndex[t[2]]};
        if (mapped[0] != removed && mapped[1] != removed && mapped[2] != removed) mesh.triangles[out++] = mapped;
    }
    const std::size_t dropped = mesh.triangles.size() - out;
    mesh.triangles.resize(out);

    compact(mesh.positions, keep);
    compact(mesh.normals, keep);
    compact(mesh.gray, keep);
    compact(mesh.labels, keep);
    for (auto& [name, values] : mesh.scalars) compact(values, keep);
    if (vertexLines) compact(*vertexLines, keep);
    return dropped;
}

} // namespace soma::io::detail
