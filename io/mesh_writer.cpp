// Writers: binary little-endian PLY with every attribute (reads back bit for bit), OBJ
// (positions, normals, faces) and binary STL (positions, facet normals).

#include "io/parse_util.h"

#include <spdlog/fmt/fmt.h>

#include <cmath>

namespace soma::io::detail {
namespace {

/// Scalar names the PLY reader gives another meaning; writing them as scalars would not read back.
bool isReservedScalarName(const std::string& name, bool meshHasGray) {
    for (const char* r : {"x", "y", "z", "nx", "ny", "nz", "gray", "label", "red", "green", "blue", "alpha"})
        if (name == r) return true;
    // Without a gray channel the reader would take these as the gray level.
    return !meshHasGray && (name == "intensity" || name == "quality");
}

/// Any name the PLY header tokenizer reads back as one token.
bool isPlyName(const std::string& name) {
    return !name.empty() && name.find_first_of(" \t\r\n\f\v") == std::string::npos;
}

void checkAttributeSize(std::size_t size, std::size_t vertices, const std::string& what, const std::string& path) {
    if (size != 0 && size != vertices)
        fail(path, fmt::format("cannot write: {} has {} entries for {} vertices", what, size, vertices));
}

/// A writer must never produce a file our own strict readers would reject.
void checkWritable(const Mesh& mesh, const std::string& path) {
    const std::size_t n = mesh.positions.size();
    if (n == 0) fail(path, "cannot write a mesh with no vertices");
    if (n > 0x7fffffffu) fail(path, "cannot write: more vertices than 32-bit signed indices allow");
    checkAttributeSize(mesh.normals.size(), n, "normals", path);
    checkAttributeSize(mesh.gray.size(), n, "gray", path);
    checkAttributeSize(mesh.labels.size(), n, "labels", path);
    for (const auto& [name, values] : mesh.scalars) {
        checkAttributeSize(values.size(), n, "scalar '" + name + "'", path);
        if (!isPlyName(name) || isReservedScalarName(name, !mesh.gray.empty()))
            fail(path, fmt::format("cannot write scalar '{}': the name is empty, has spaces or is reserved", name));
    }
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        for (std::uint32_t v : mesh.triangles[t])
            if (v >= n) fail(path, fmt::format("cannot write: triangle {} uses vertex {} of {}", t, v, n));
}

Vec3f faceNormal(const Mesh& mesh, const Triangle& t) {
    const Vec3f &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(length > 0)) return {0, 0, 0};
    return {float(n[0] / length), float(n[1] / length), float(n[2] / length)};
}

} // namespace

void encodePly(const Mesh& mesh, const std::string& path, ByteSink& sink) {
    checkWritable(mesh, path);
    std::string& out = sink.buffer();
    out += fmt::format("ply\nformat binary_little_endian 1.0\ncomment written by Somagraph\n"
                       "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n",
                       mesh.positions.size());
    if (!mesh.normals.empty()) out += "property float nx\nproperty float ny\nproperty float nz\n";
    if (!mesh.gray.empty()) out += "property float gray\n";
    if (!mesh.labels.empty()) out += "property int label\n";
    for (const auto& [name, values] : mesh.scalars) out += "property float " + name + "\n";
    if (!mesh.triangles.empty())
        out += fmt::format("element face {}\nproperty list uchar int vertex_indices\n", mesh.triangles.size());
    out += "end_header\n";

    std::vector<const std::vector<float>*> scalars;
    for (const auto& entry : mesh.scalars) scalars.push_back(&entry.second);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        for (float c : mesh.positions[i]) putLittleEndian(out, c);
        if (!mesh.normals.empty())
            for (float c : mesh.normals[i]) putLittleEndian(out, c);
        if (!mesh.gray.empty()) putLittleEndian(out, mesh.gray[i]);
        if (!mesh.labels.empty()) putLittleEndian(out, mesh.labels[i]);
        for (const auto* values : scalars) putLittleEndian(out, (*values)[i]);
        sink.flushIfFull();
    }
    for (const Triangle& t : mesh.triangles) {
        putLittleEndian(out, std::uint8_t{3});
        for (std::uint32_t v : t) putLittleEndian(out, static_cast<std::int32_t>(v));
        sink.flushIfFull();
    }
    sink.flush();
}

void encodeObj(const Mesh& mesh, const std::string& path, ByteSink& sink) {
    checkWritable(mesh, path);
    // %.9g keeps every float exactly.
    std::string& out = sink.buffer();
    out += "# written by Somagraph\n";
    for (const Vec3f& p : mesh.positions) {
        out += fmt::format("v {:.9g} {:.9g} {:.9g}\n", p[0], p[1], p[2]);
        sink.flushIfFull();
    }
    for (const Vec3f& n : mesh.normals) {
        out += fmt::format("vn {:.9g} {:.9g} {:.9g}\n", n[0], n[1], n[2]);
        sink.flushIfFull();
    }
    const bool normals = !mesh.normals.empty();
    for (const Triangle& t : mesh.triangles) {
        if (normals)
            out += fmt::format("f {0}//{0} {1}//{1} {2}//{2}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        else
            out += fmt::format("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        sink.flushIfFull();
    }
    sink.flush();
}

void encodeStl(const Mesh& mesh, const std::string& path, ByteSink& sink) {
    checkWritable(mesh, path);
    if (mesh.triangles.empty()) fail(path, "cannot write a point cloud as STL (no triangles)");
    if (mesh.triangles.size() > 0xffffffffu) fail(path, "cannot write: too many triangles for STL");
    std::string header = "binary STL written by Somagraph";
    header.resize(80, ' ');
    std::string& out = sink.buffer();
    out += header;
    putLittleEndian(out, static_cast<std::uint32_t>(mesh.triangles.size()));
    for (const Triangle& t : mesh.triangles) {
        for (float c : faceNormal(mesh, t)) putLittleEndian(out, c);
        for (std::uint32_t v : t)
            for (float c : mesh.positions[v]) putLittleEndian(out, c);
        putLittleEndian(out, std::uint16_t{0});
        sink.flushIfFull();
    }
    sink.flush();
}

} // namespace soma::io::detail
