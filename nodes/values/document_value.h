#pragma once
/// \file document_value.h
/// \brief The Document port value: a text document meant for people (an SVG plot, a Markdown
/// report), saved as one file whose extension is its format, so results/ holds `trunk.plot.svg`.

#include "graph/value.h"

#include <string>

namespace soma::nodes {

class DocumentValue : public graph::NamedValue<DocumentValue> {
public:
    static constexpr const char* kTypeName = "Document";
    /// `format` is the file extension without the dot: "svg", "md", "txt", "html".
    DocumentValue(std::string format, std::string text);
    const std::string& format() const { return format_; }
    const std::string& text() const { return text_; }

    graph::Hash128 contentHash() const override;
    std::size_t byteSize() const override { return sizeof(*this) + text_.size(); }
    std::string summary() const override;

private:
    std::string format_, text_;
};

graph::ValueType documentValueType();

} // namespace soma::nodes
