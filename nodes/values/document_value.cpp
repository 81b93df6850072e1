#include "nodes/values/document_value.h"

#include "graph/hash.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace soma::nodes {

namespace fs = std::filesystem;

static const char* const kFormats[] = {"svg", "md", "txt", "html"};

DocumentValue::DocumentValue(std::string format, std::string text)
    : format_(std::move(format)), text_(std::move(text)) {
    for (const char* f : kFormats)
        if (format_ == f) return;
    throw std::invalid_argument("Document: unknown format '" + format_ + "' (svg, md, txt, html)");
}

graph::Hash128 DocumentValue::contentHash() const {
    graph::Hasher h;
    h.field(format_).field(text_);
    return h.digest();
}

std::string DocumentValue::summary() const { return fmt::format("{} document, {} bytes", format_, text_.size()); }

graph::ValueType documentValueType() {
    return graph::makeValueType<DocumentValue>(
        "a document for people (SVG plot, Markdown report); one file, extension = format",
        [](const DocumentValue& doc, const fs::path& dir, const std::string& stem) {
        std::string name = stem + "." + doc.format();
        std::ofstream out(dir / name, std::ios::binary);
        out << doc.text();
        if (!out.flush()) throw std::runtime_error("cannot write " + (dir / name).string());
        return std::vector<std::string>{name};
        },
        [](const fs::path& dir, const std::string& stem) -> graph::ValuePtr {
            for (const char* format : kFormats) {
                fs::path file = dir / (stem + "." + format);
                if (!fs::exists(file)) continue;
                std::ifstream in(file, std::ios::binary);
                std::ostringstream text;
                text << in.rdbuf();
                if (!in.good() && !in.eof()) throw graph::ValueLoadError("cannot read " + file.string());
                return std::make_shared<DocumentValue>(format, text.str());
            }
            throw graph::ValueLoadError("no document " + (dir / stem).string() + ".{svg,md,txt,html}");
        });
}

} // namespace soma::nodes
