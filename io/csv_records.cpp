#include "io/csv_records.h"

#include <algorithm>
#include <cctype>

namespace soma::io {

namespace {

std::string trimmed(const std::string& s) {
    std::size_t first = s.find_first_not_of(" \t\r");
    if (first == std::string::npos) return {};
    return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// Parses one field at a time; `raw` holds unquoted text, trimmed when the field ends.
struct FieldBuilder {
    CsvField field;
    std::string raw;
    bool inQuotes = false, closed = false;

    void finish(CsvRecord& record) {
        if (!field.quoted) field.text = trimmed(raw);
        record.fields.push_back(std::move(field));
        *this = FieldBuilder{};
    }
};

} // namespace

bool CsvRecordReader::next(CsvRecord& record) {
    record.fields.clear();
    std::string line;
    if (!std::getline(in_, line)) return false;
    record.line = ++lineNo_;
    if (lineNo_ == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    FieldBuilder b;
    for (std::size_t i = 0;; ++i) {
        if (i == line.size()) {
            if (!b.inQuotes) break;
            if (!std::getline(in_, line)) throw CsvSyntaxError(record.line, "unterminated quoted field");
            ++lineNo_;
            b.field.text += '\n';
            i = static_cast<std::size_t>(-1);
            continue;
        }
        char c = line[i];
        if (b.inQuotes) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
                b.field.text += '"', ++i;
            else if (c == '"')
                b.inQuotes = false, b.closed = true;
            else
                b.field.text += c;
        } else if (c == delimiter_) {
            b.finish(record);
        } else if (c == '"' && trimmed(b.raw).empty() && !b.closed) {
            b.inQuotes = true, b.field.quoted = true;
        } else if (b.closed && c != ' ' && c != '\t' && c != '\r') {
            throw CsvSyntaxError(lineNo_,
                                 "text after a closing quote in field " + std::to_string(record.fields.size() + 1));
        } else {
            b.raw += c;
        }
    }
    b.finish(record);
    return true;
}

bool isBlank(const CsvRecord& record) {
    return std::all_of(record.fields.begin(), record.fields.end(),
                       [](const CsvField& f) { return f.text.empty() && !f.quoted; });
}

std::string quotedCsvCell(const std::string& text) {
    std::string out = "\"";
    for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

std::string csvCell(const std::string& text) {
    bool plain = !text.empty() && text.find_first_of(",\"\r\n") == std::string::npos &&
                 !std::isspace(static_cast<unsigned char>(text.front())) &&
                 !std::isspace(static_cast<unsigned char>(text.back()));
    return plain ? text : quotedCsvCell(text);
}

} // namespace soma::io
