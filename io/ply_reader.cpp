// PLY reader: ASCII and binary (both endians), any element order, unknown elements and list
// properties skipped. Our own parser rather than OpenMesh's, so that every lie in a header and
// every truncation is reported with the element it hit (docs/platform.md).

#include "io/parse_util.h"

#include <spdlog/fmt/fmt.h>

#include <cmath>
#include <limits>
#include <set>

namespace soma::io::detail {
namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;
    bool isList = false;
    PlyType countType = PlyType::UInt8;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
    std::set<std::string> propertyNames; ///< a set: a hostile header may declare millions
};

struct PlyHeader {
    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
    std::set<std::string> elementNames;
    std::size_t dataOffset = 0;
    std::size_t dataLine = 0;
};

std::optional<PlyType> parseType(std::string_view name) {
    static const std::pair<std::string_view, PlyType> names[] = {
        {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
        {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
        {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
        {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
        {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
        {"float64", PlyType::Float64}};
    for (const auto& [n, t] : names)
        if (n == name) return t;
    return std::nullopt;
}

const char* typeName(PlyType t) {
    static const char* names[] = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double"};
    return names[static_cast<int>(t)];
}

std::size_t typeSize(PlyType t) {
    static const std::size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
    return sizes[static_cast<int>(t)];
}

bool isFloatType(PlyType t) { return t == PlyType::Float32 || t == PlyType::Float64; }

/// The largest value of an integer type, used to map integer gray levels and colours to [0, 1].
/// 32-bit integer colours are in practice 0-255 values written with a wide type.
double grayFullScale(PlyType t) {
    switch (t) {
    case PlyType::Int16:
    case PlyType::UInt16: return 65535.0;
    case PlyType::Float32:
    case PlyType::Float64: return 1.0;
    default: return 255.0;
    }
}

// ---------------------------------------------------------------------------------------------
// Header

void parseProperty(const std::vector<std::string_view>& tokens, PlyHeader& header, const std::string& path,
                   std::size_t line) {
    if (header.elements.empty()) failAt(path, line, "property before any element");
    PlyProperty property;
    const bool isList = tokens.size() >= 2 && tokens[1] == "list";
    if (tokens.size() != (isList ? 5u : 3u))
        failAt(path, line,
               "malformed property line (expected 'property TYPE NAME' or "
               "'property list COUNT_TYPE ITEM_TYPE NAME')");
    const auto typeToken = tokens[isList ? 3 : 1];
    const auto type = parseType(typeToken);
    if (!type) failAt(path, line, fmt::format("unknown property type {}", describeToken(typeToken)));
    property.type = *type;
    property.isList = isList;
    if (isList) {
        const auto countType = parseType(tokens[2]);
        if (!countType || isFloatType(*countType))
            failAt(path, line, fmt::format("bad list count type {}", describeToken(tokens[2])));
        property.countType = *countType;
    }
    property.name = std::string(tokens.back());
    PlyElement& element = header.elements.back();
    if (!element.propertyNames.insert(property.name).second)
        failAt(path, line, fmt::format("duplicate property '{}' in element '{}'", property.name, element.name));
    element.properties.push_back(property);
}

void parseElement(const std::vector<std::string_view>& tokens, PlyHeader& header, const std::string& path,
                  std::size_t line) {
    const auto count = tokens.size() == 3 ? parseInteger(tokens[2]) : std::nullopt;
    if (!count || *count < 0) failAt(path, line, "malformed element line (expected 'element NAME COUNT')");
    const std::string name(tokens[1]);
    if (!header.elementNames.insert(name).second) failAt(path, line, fmt::format("duplicate element '{}'", name));
    PlyElement element;
    element.name = name;
    element.count = static_cast<std::uint64_t>(*count);
    header.elements.push_back(std::move(element));
}

PlyFormat parseFormat(const std::vector<std::string_view>& tokens, const std::string& path, std::size_t line) {
    if (tokens.size() != 3 || tokens[2] != "1.0")
        failAt(path, line, "malformed format line (expected 'format KIND 1.0')");
    if (tokens[1] == "ascii") return PlyFormat::Ascii;
    if (tokens[1] == "binary_little_endian") return PlyFormat::BinaryLittleEndian;
    if (tokens[1] == "binary_big_endian") return PlyFormat::BinaryBigEndian;
    failAt(path, line, fmt::format("unknown format {}", describeToken(tokens[1])));
}

PlyHeader parseHeader(std::string_view bytes, const std::string& path) {
    TextCursor cursor(bytes);
    const auto magic = cursor.line();
    if (!magic || *magic != "ply") fail(path, "not a PLY file (first line is not 'ply')");
    PlyHeader header;
    bool haveFormat = false;
    std::vector<std::string_view> tokens;
    while (true) {
        const std::size_t line = cursor.lineNumber();
        const auto text = cursor.line();
        if (!text) fail(path, "header has no end_header line");
        splitTokens(*text, tokens);
        if (tokens.empty() || tokens[0] == "comment" || tokens[0] == "obj_info") continue;
        if (tokens[0] == "end_header") break;
        if (tokens[0] == "format") {
            header.format = parseFormat(tokens, path, line);
            haveFormat = true;
        } else if (tokens[0] == "element") {
            parseElement(tokens, header, path, line);
        } else if (tokens[0] == "property") {
            parseProperty(tokens, header, path, line);
        } else {
            failAt(path, line, fmt::format("unknown header keyword {}", describeToken(tokens[0])));
        }
    }
    if (!haveFormat) fail(path, "header has no format line");
    header.dataOffset = cursor.offset();
    header.dataLine = cursor.lineNumber();
    return header;
}

// ---------------------------------------------------------------------------------------------
// Value sources: the element readers below are written once for both encodings.

/// Thrown by a source when a value is missing or malformed; carries "found ...".
struct ValueError {
    std::string found;
};

bool fitsType(double v, PlyType t) {
    if (isFloatType(t)) return true;
    if (v != std::floor(v)) return false;
    switch (t) {
    case PlyType::Int8: return v >= -128 && v <= 127;
    case PlyType::UInt8: return v >= 0 && v <= 255;
    case PlyType::Int16: return v >= -32768 && v <= 32767;
    case PlyType::UInt16: return v >= 0 && v <= 65535;
    case PlyType::Int32: return v >= -2147483648.0 && v <= 2147483647.0;
    default: return v >= 0 && v <= 4294967295.0;
    }
}

class AsciiSource {
public:
    AsciiSource(std::string_view text, std::size_t firstLine) : cursor_(text), lineOffset_(firstLine - 1) {}
    double next(PlyType type) {
        const auto token = cursor_.token();
        const auto value = token ? parseDouble(*token) : std::nullopt;
        if (!value || !fitsType(*value, type)) throw ValueError{describeToken(token)};
        return *value;
    }
    void skip(PlyType type, std::uint64_t n) {
        for (std::uint64_t i = 0; i < n; ++i) (void)next(type);
    }
    std::size_t line() const { return cursor_.lineNumber() + lineOffset_; }
    std::optional<std::string_view> leftover() { return cursor_.atEnd() ? std::nullopt : cursor_.token(); }

private:
    TextCursor cursor_;
    std::size_t lineOffset_ = 0;
};

class BinarySource {
public:
    BinarySource(std::string_view bytes, bool bigEndian) : reader_(bytes, bigEndian) {}
    double next(PlyType type) {
        try {
            return read(type);
        } catch (const EndOfData&) {
            throw ValueError{"end of file"};
        }
    }
    void skip(PlyType type, std::uint64_t n) {
        if (n > reader_.remaining() / typeSize(type)) throw ValueError{"end of file"};
        reader_.skip(static_cast<std::size_t>(n * typeSize(type)));
    }
    std::size_t line() const { return 0; }
    std::size_t remaining() const { return reader_.remaining(); }

private:
    double read(PlyType type) {
        switch (type) {
        case PlyType::Int8: return reader_.get<std::int8_t>();
        case PlyType::UInt8: return reader_.get<std::uint8_t>();
        case PlyType::Int16: return reader_.get<std::int16_t>();
        case PlyType::UInt16: return reader_.get<std::uint16_t>();
        case PlyType::Int32: return reader_.get<std::int32_t>();
        case PlyType::UInt32: return reader_.get<std::uint32_t>();
        case PlyType::Float32: return reader_.get<float>();
        default: return reader_.get<double>();
        }
    }
    ByteReader reader_;
};

// ---------------------------------------------------------------------------------------------
// Elements

/// What each vertex property feeds in the Mesh.
enum class Role { X, Y, Z, NX, NY, NZ, Gray, Red, Green, Blue, Label, Scalar, Ignore };

struct VertexLayout {
    std::vector<Role> roles;
    std::vector<std::vector<float>*> scalarTargets; ///< per property, for Role::Scalar
    bool hasNormals = false, hasGray = false, grayFromRgb = false, hasLabels = false;
    double rgbFullScale = 255.0, grayScale = 1.0;
};

VertexLayout planVertexLayout(const PlyElement& vertex, Mesh& mesh, const std::string& path) {
    const auto find = [&](std::string_view name) -> int {
        for (std::size_t i = 0; i < vertex.properties.size(); ++i)
            if (vertex.properties[i].name == name && !vertex.properties[i].isList) return static_cast<int>(i);
        return -1;
    };
    VertexLayout layout;
    layout.roles.assign(vertex.properties.size(), Role::Ignore);
    layout.scalarTargets.assign(vertex.properties.size(), nullptr);
    const auto assign = [&](const char* name, Role role) {
        const int i = find(name);
        if (i >= 0) layout.roles[i] = role;
        return i >= 0;
    };
    if (!assign("x", Role::X) || !assign("y", Role::Y) || !assign("z", Role::Z))
        fail(path, "vertex element lacks one of the properties x, y, z");
    if (find("nx") >= 0 && find("ny") >= 0 && find("nz") >= 0)
        layout.hasNormals = assign("nx", Role::NX) && assign("ny", Role::NY) && assign("nz", Role::NZ);
    for (const char* name : {"gray", "intensity", "quality"}) {
        if (find(name) >= 0) {
            assign(name, Role::Gray);
            layout.hasGray = true;
            layout.grayScale = grayFullScale(vertex.properties[find(name)].type);
            break;
        }
    }
    if (!layout.hasGray && find("red") >= 0 && find("green") >= 0 && find("blue") >= 0) {
        assign("red", Role::Red), assign("green", Role::Green), assign("blue", Role::Blue);
        layout.hasGray = layout.grayFromRgb = true;
        layout.rgbFullScale = grayFullScale(vertex.properties[find("red")].type);
    }
    layout.hasLabels = assign("label", Role::Label);
    // Reserved names never become scalars, so that a written mesh reads back identically.
    static const std::string_view reserved[] = {"x",    "y",     "z",   "nx",    "ny",   "nz",
                                                "gray", "label", "red", "green", "blue", "alpha"};
    for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
        const PlyProperty& p = vertex.properties[i];
        bool isReserved = false;
        for (auto r : reserved) isReserved = isReserved || p.name == r;
        if (layout.roles[i] == Role::Ignore && !p.isList && isFloatType(p.type) && !isReserved) {
            layout.roles[i] = Role::Scalar;
            layout.scalarTargets[i] = &mesh.scalars[p.name];
        }
    }
    return layout;
}

/// Reads one list property's count, checking it is a usable length.
template <class Source>
std::uint64_t readListCount(Source& source, const PlyProperty& p) {
    const double count = source.next(p.countType);
    if (count < 0) throw ValueError{fmt::format("negative list length {}", count)};
    return static_cast<std::uint64_t>(count);
}

/// Formats the context of a failure inside an element instance and throws.
[[noreturn]] void failInElement(const std::string& path, std::size_t line, const PlyElement& e, std::uint64_t index,
                                const std::string& what) {
    const std::string message = fmt::format("{} {}: {}", e.name, index, what);
    if (line > 0) failAt(path, line, message);
    fail(path, message);
}

template <class Source>
void readVertices(Source& source, const PlyElement& element, Mesh& mesh, std::size_t reserve,
                  std::vector<std::uint32_t>& vertexLines, const std::string& path) {
    const VertexLayout layout = planVertexLayout(element, mesh, path);
    mesh.positions.reserve(reserve);
    std::vector<double> values(element.properties.size());
    std::uint64_t i = 0;
    std::size_t p = 0;
    try {
        for (; i < element.count; ++i) {
            for (p = 0; p < element.properties.size(); ++p) {
                const PlyProperty& property = element.properties[p];
                if (property.isList)
                    source.skip(property.type, readListCount(source, property));
                else
                    values[p] = source.next(property.type);
            }
            // ASCII: the line of the vertex's last value, which is its line in any usual file.
            if (const std::size_t line = source.line(); line > 0)
                vertexLines.push_back(static_cast<std::uint32_t>(line));
            Vec3f position{}, normal{};
            double rgb[3] = {0, 0, 0};
            for (p = 0; p < element.properties.size(); ++p) {
                const auto v = values[p];
                switch (layout.roles[p]) {
                case Role::X: position[0] = static_cast<float>(v); break;
                case Role::Y: position[1] = static_cast<float>(v); break;
                case Role::Z: position[2] = static_cast<float>(v); break;
                case Role::NX: normal[0] = static_cast<float>(v); break;
                case Role::NY: normal[1] = static_cast<float>(v); break;
                case Role::NZ: normal[2] = static_cast<float>(v); break;
                case Role::Gray: mesh.gray.push_back(static_cast<float>(v / layout.grayScale)); break;
                case Role::Red: rgb[0] = v; break;
                case Role::Green: rgb[1] = v; break;
                case Role::Blue: rgb[2] = v; break;
                case Role::Label:
                    if (!fitsType(v, PlyType::Int32))
                        throw ValueError{fmt::format("label {} that is not a 32-bit integer", v)};
                    mesh.labels.push_back(static_cast<std::int32_t>(v));
                    break;
                case Role::Scalar: layout.scalarTargets[p]->push_back(static_cast<float>(v)); break;
                case Role::Ignore: break;
                }
            }
            mesh.positions.push_back(position);
            if (layout.hasNormals) mesh.normals.push_back(normal);
            if (layout.grayFromRgb)
                mesh.gray.push_back(static_cast<float>(grayFromRgb(rgb[0], rgb[1], rgb[2]) / layout.rgbFullScale));
        }
    } catch (const ValueError& e) {
        const PlyProperty& property = element.properties[std::min(p, element.properties.size() - 1)];
        failInElement(
            path, source.line(), element, i,
            fmt::format("property '{}': expected {}, found {}", property.name, typeName(property.type), e.found));
    }
}

int findFaceIndexList(const PlyElement& face, const std::string& path) {
    for (std::size_t i = 0; i < face.properties.size(); ++i)
        if (face.properties[i].isList &&
            (face.properties[i].name == "vertex_indices" || face.properties[i].name == "vertex_index"))
            return static_cast<int>(i);
    fail(path, "face element has no list property vertex_indices or vertex_index");
}

template <class Source>
void readFaces(Source& source, const PlyElement& element, std::uint64_t vertexCount, Mesh& mesh, std::size_t reserve,
               const std::string& path) {
    const int indexList = findFaceIndexList(element, path);
    mesh.triangles.reserve(reserve);
    std::vector<std::uint32_t> corners;
    std::uint64_t i = 0;
    try {
        for (; i < element.count; ++i) {
            for (std::size_t p = 0; p < element.properties.size(); ++p) {
                const PlyProperty& property = element.properties[p];
                if (!property.isList) {
                    (void)source.next(property.type);
                    continue;
                }
                const std::uint64_t count = readListCount(source, property);
                if (static_cast<int>(p) != indexList) {
                    source.skip(property.type, count);
                    continue;
                }
                corners.clear();
                for (std::uint64_t k = 0; k < count; ++k) {
                    const double index = source.next(property.type);
                    if (!(index >= 0 && index < static_cast<double>(vertexCount)) || index != std::floor(index))
                        throw ValueError{
                            fmt::format("index {} out of range (file has {} vertices)", index, vertexCount)};
                    corners.push_back(static_cast<std::uint32_t>(index));
                }
                if (corners.size() < 3)
                    throw ValueError{fmt::format("{} vertices, a face needs at least 3", corners.size())};
                // Polygons become a fan around their first corner.
                for (std::size_t k = 1; k + 1 < corners.size(); ++k)
                    mesh.triangles.push_back({corners[0], corners[k], corners[k + 1]});
            }
        }
    } catch (const ValueError& e) {
        failInElement(path, source.line(), element, i, "expected vertex indices, found " + e.found);
    }
}

template <class Source>
void skipElement(Source& source, const PlyElement& element, const std::string& path) {
    if (element.properties.empty()) return; // nothing to read, however large the count
    std::uint64_t i = 0;
    try {
        for (; i < element.count; ++i)
            for (const PlyProperty& property : element.properties) {
                if (property.isList)
                    source.skip(property.type, readListCount(source, property));
                else
                    (void)source.next(property.type);
            }
    } catch (const ValueError& e) {
        failInElement(path, source.line(), element, i, "truncated or malformed, found " + e.found);
    }
}

/// The fewest bytes one instance of an element can take in a binary file.
std::size_t minimumBinarySize(const PlyElement& element) {
    std::size_t size = 0;
    for (const PlyProperty& p : element.properties) size += typeSize(p.isList ? p.countType : p.type);
    return size;
}

/// Binary files let us catch a header that lies about counts before reading anything.
void checkDeclaredSizes(const PlyHeader& header, std::size_t dataBytes, const std::string& path) {
    std::uint64_t left = dataBytes;
    for (const PlyElement& element : header.elements) {
        const std::size_t size = minimumBinarySize(element);
        if (size > 0 && element.count > left / size)
            fail(path, fmt::format("header declares {} {} elements (at least {:.0f} bytes) but only {} "
                                   "bytes of data are left for them",
                                   element.count, element.name, double(element.count) * double(size), left));
        left -= element.count * size;
    }
}

const PlyElement* findElement(const PlyHeader& header, std::string_view name) {
    for (const PlyElement& e : header.elements)
        if (e.name == name) return &e;
    return nullptr;
}

template <class Source>
ParsedMesh readBody(Source& source, const PlyHeader& header, std::size_t dataBytes, const std::string& path) {
    const PlyElement* vertex = findElement(header, "vertex");
    if (!vertex) fail(path, "header declares no vertex element");
    if (vertex->count > std::numeric_limits<std::uint32_t>::max())
        fail(path, fmt::format("header declares {} vertices, more than 32-bit indices allow", vertex->count));
    ParsedMesh parsed;
    for (const PlyElement& element : header.elements) {
        const std::size_t perItem = std::max<std::size_t>(minimumBinarySize(element), 1);
        const std::size_t reserve = cappedReserve(element.count, dataBytes, perItem);
        if (&element == vertex)
            readVertices(source, element, parsed.mesh, reserve, parsed.vertexLines, path);
        else if (element.name == "face")
            readFaces(source, element, vertex->count, parsed.mesh, reserve, path);
        else
            skipElement(source, element, path);
    }
    return parsed;
}

} // namespace

ParsedMesh readPly(std::string_view bytes, const std::string& path) {
    const PlyHeader header = parseHeader(bytes, path);
    const std::string_view data = bytes.substr(header.dataOffset);
    if (header.format == PlyFormat::Ascii) {
        AsciiSource source(data, header.dataLine);
        ParsedMesh parsed = readBody(source, header, data.size(), path);
        if (const auto extra = source.leftover())
            failAt(
                path, source.line(),
                fmt::format("unexpected {} after the last element (do the header counts lie?)", describeToken(extra)));
        return parsed;
    }
    checkDeclaredSizes(header, data.size(), path);
    BinarySource source(data, header.format == PlyFormat::BinaryBigEndian);
    ParsedMesh parsed = readBody(source, header, data.size(), path);
    if (source.remaining() > 0)
        fail(path, fmt::format("{} bytes after the last element (do the header counts lie?)", source.remaining()));
    return parsed;
}

} // namespace soma::io::detail
