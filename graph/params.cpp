#include "graph/params.h"

#include <charconv>
#include <cstdio>

#include <algorithm>

namespace soma::graph {

const char* paramKindName(ParamKind kind) {
    switch (kind) {
    case ParamKind::Bool: return "bool";
    case ParamKind::Int: return "int";
    case ParamKind::Float: return "float";
    case ParamKind::String: return "string";
    case ParamKind::Enum: return "enum";
    case ParamKind::FloatList: return "float list";
    case ParamKind::Path: return "path";
    }
    return "?";
}

namespace {

std::string shortest(double value) {
    char buffer[64];
    auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general);
    return std::string(buffer, result.ptr);
}

// Hex float is exact and locale-independent: 0.1 and 0.1000000000000000055 hash alike only
// when they are the same double.
std::string exact(double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%a", value == 0.0 ? 0.0 : value);
    return buffer;
}

} // namespace

std::string canonicalText(const ParamValue& value) {
    struct Visitor {
        std::string operator()(bool v) const { return v ? "b:true" : "b:false"; }
        std::string operator()(std::int64_t v) const { return "i:" + std::to_string(v); }
        std::string operator()(double v) const { return "f:" + exact(v); }
        std::string operator()(const std::string& v) const { return "s:" + std::to_string(v.size()) + ":" + v; }
        std::string operator()(const std::vector<double>& v) const {
            std::string text = "l:" + std::to_string(v.size());
            for (double x : v) text += "," + exact(x);
            return text;
        }
    };
    return std::visit(Visitor{}, value);
}

std::string displayText(const ParamValue& value) {
    struct Visitor {
        std::string operator()(bool v) const { return v ? "true" : "false"; }
        std::string operator()(std::int64_t v) const { return std::to_string(v); }
        std::string operator()(double v) const { return shortest(v); }
        std::string operator()(const std::string& v) const { return v; }
        std::string operator()(const std::vector<double>& v) const {
            std::string text = "[";
            for (std::size_t i = 0; i < v.size(); ++i) text += (i ? ", " : "") + shortest(v[i]);
            return text + "]";
        }
    };
    return std::visit(Visitor{}, value);
}

std::vector<std::string> Params::list(const std::string& name) const {
    const std::string& text = this->text(name);
    std::vector<std::string> items;
    for (std::size_t start = 0; start <= text.size();) {
        std::size_t end = std::min(text.find(',', start), text.size());
        std::string item = text.substr(start, end - start);
        item.erase(0, item.find_first_not_of(' '));
        item.erase(item.find_last_not_of(' ') + 1);
        if (!item.empty()) items.push_back(item);
        start = end + 1;
    }
    return items;
}

const ParamValue& Params::get(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) throw std::out_of_range("no parameter '" + name + "'");
    return it->second;
}

} // namespace soma::graph
