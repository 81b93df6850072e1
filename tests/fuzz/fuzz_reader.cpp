// libFuzzer target for one reader, chosen at build time by SOMA_FUZZ_EXTENSION.
// Input: one byte of read options, then the file. Beyond "no crash, no hang, no huge
// allocation" it checks what every reader promises: a returned mesh is complete and
// consistent, and it survives a PLY and an OBJ round trip unchanged.

#include "io/mesh_io.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace soma::io;

namespace {

[[noreturn]] void violated(const char* what) {
    std::fprintf(stderr, "invariant violated: %s\n", what);
    std::abort();
}

ReadOptions optionsFrom(std::uint8_t flags) {
    ReadOptions options;
    options.dropNonFinite = flags & 1;
    options.up = flags & 2 ? UpAxis::Y : UpAxis::Z;
    options.units = static_cast<LengthUnit>((flags >> 2) & 3);
    if ((flags & 16) && std::strcmp(SOMA_FUZZ_EXTENSION, "obj") == 0) options.objGroups = {"body"};
    return options;
}

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void checkConsistent(const Mesh& m) {
    const std::size_t n = m.positions.size();
    if (n == 0) violated("a mesh without vertices was returned");
    for (const Vec3f& p : m.positions)
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) violated("non-finite position");
    for (const Triangle& t : m.triangles)
        if (t[0] >= n || t[1] >= n || t[2] >= n) violated("triangle index out of range");
    const auto sized = [n](std::size_t s) { return s == 0 || s == n; };
    if (!sized(m.normals.size()) || !sized(m.gray.size()) || !sized(m.labels.size())) violated("attribute size");
    for (const auto& [name, values] : m.scalars)
        if (!sized(values.size())) violated("scalar size");
}

void checkPlyRoundTrip(const Mesh& m) {
    const Mesh back = readMeshFromMemory(writeMeshToMemory("rt.ply", m), "rt.ply");
    if (!sameBits(back.positions, m.positions) || back.triangles != m.triangles || !sameBits(back.normals, m.normals) ||
        !sameBits(back.gray, m.gray) || back.labels != m.labels)
        violated("PLY round trip changed the mesh");
    if (back.scalars.size() != m.scalars.size()) violated("PLY round trip changed the scalar set");
    for (const auto& [name, values] : m.scalars)
        if (!back.scalars.count(name) || !sameBits(back.scalars.at(name), values))
            violated("PLY round trip changed a scalar");
}

void checkObjRoundTrip(const Mesh& m) {
    const Mesh back = readMeshFromMemory(writeMeshToMemory("rt.obj", m), "rt.obj");
    // OBJ keeps positions (printed with 9 digits, exact for floats) and triangles.
    if (!sameBits(back.positions, m.positions) || back.triangles != m.triangles)
        violated("OBJ round trip changed the mesh");
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    spdlog::set_level(spdlog::level::off); // dropNonFinite warnings would flood the output
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    Mesh mesh;
    try {
        mesh = readMeshFromMemory(bytes, "fuzz." SOMA_FUZZ_EXTENSION, optionsFrom(data[0]));
    } catch (const MeshIoError& e) {
        if (std::string_view(e.what()).rfind("fuzz." SOMA_FUZZ_EXTENSION ":", 0) != 0)
            violated("error message does not start with the path");
        return 0;
    }
    checkConsistent(mesh);
    try {
        checkPlyRoundTrip(mesh);
        checkObjRoundTrip(mesh);
    } catch (const MeshIoError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        violated("a mesh the reader returned could not be written and read back");
    }
    return 0;
}
