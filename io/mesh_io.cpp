// Format dispatch and the post-processing every reader shares: non-finite coordinates, empty
// results, units and up axis.

#include "io/mesh_io.h"
#include "io/body_frame.h"
#include "io/parse_util.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace soma::io {
namespace {

using detail::fail;

std::string extensionOf(const std::string& path) {
    const std::size_t dot = path.find_last_of('.');
    const std::size_t slash = path.find_last_of("/\\");
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

[[noreturn]] void failUnknownExtension(const std::string& path, const std::string& ext, const char* expected) {
    fail(path, fmt::format("unknown mesh file extension '{}' (expected {})", ext, expected));
}

/// A file's bytes, mapped read-only when it is a regular file. Mapping avoids copying the file
/// into fresh memory, which on the 34 MB default scan took 133 ms (allocation, first touch of
/// its pages, read); the mapping takes 1 ms. Pipes and other special files are read into
/// memory. As with any mapped reader, a file that another process truncates while it is being
/// parsed faults (SIGBUS); the cache and io.write_mesh replace files by rename, never in place.
class FileBytes {
public:
    explicit FileBytes(const std::string& path) {
        fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd_ < 0) fail(path, fmt::format("cannot open for reading ({})", std::strerror(errno)));
        struct stat st {};
        if (::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
            void* map =
                ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd_, 0);
            if (map != MAP_FAILED) {
                map_ = map;
                size_ = static_cast<std::size_t>(st.st_size);
                return;
            }
        }
        readAll(path);
    }
    ~FileBytes() {
        if (map_) ::munmap(map_, size_);
        ::close(fd_);
    }
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;

    std::string_view bytes() const {
        return map_ ? std::string_view(static_cast<const char*>(map_), size_) : std::string_view(copy_);
    }

private:
    void readAll(const std::string& path) {
        char buffer[1 << 16];
        while (true) {
            const ssize_t n = ::read(fd_, buffer, sizeof buffer);
            if (n == 0) return;
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) fail(path, fmt::format("read error after {} bytes ({})", copy_.size(), std::strerror(errno)));
            copy_.append(buffer, static_cast<std::size_t>(n));
        }
    }
    int fd_ = -1;
    void* map_ = nullptr;
    std::size_t size_ = 0;
    std::string copy_;
};

bool isFinite(const Vec3f& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

/// Fails on the first non-finite vertex, or drops them all (with the triangles using them).
void handleNonFinite(detail::ParsedMesh& parsed, const std::string& path, bool drop) {
    Mesh& mesh = parsed.mesh;
    std::vector<bool> keep(mesh.positions.size());
    std::size_t bad = 0;
    for (std::size_t i = 0; i < keep.size(); ++i) {
        keep[i] = isFinite(mesh.positions[i]);
        if (keep[i] || drop) {
            bad += !keep[i];
            continue;
        }
        const Vec3f& p = mesh.positions[i];
        const std::string what = fmt::format("non-finite coordinate ({} {} {})", p[0], p[1], p[2]);
        if (i < parsed.vertexLines.size()) detail::failAt(path, parsed.vertexLines[i], "vertex: " + what);
        fail(path, fmt::format("vertex {}: {}", i, what));
    }
    if (bad == 0) return;
    const std::size_t droppedTriangles = detail::keepVertices(mesh, keep);
    spdlog::warn("{}: dropped {} vertices with non-finite coordinates and {} triangles using them", path, bad,
                 droppedTriangles);
}

/// Metres and z up.
void toMetresZUp(Mesh& mesh, LengthUnit units, UpAxis up) {
    const double scale = metresPer(units);
    for (Vec3f& p : mesh.positions) {
        if (scale != 1.0)
            for (float& c : p) c = static_cast<float>(c * scale);
        p = turnUpToZ(p, up);
    }
    for (Vec3f& n : mesh.normals) n = turnUpToZ(n, up);
}

/// The declared frame, or the guesses for what is Auto.
FileFrame resolveFrame(const Mesh& mesh, const ReadOptions& options, const std::string& path) {
    FileFrame frame;
    frame.up = options.up, frame.units = options.units;
    if (frame.up == UpAxis::Auto) frame.up = guessUpAxis(mesh, &frame.upReason, &frame.confident);
    if (frame.units == LengthUnit::Auto)
        frame.units = guessLengthUnit(extentAlong(mesh, frame.up), path, &frame.unitsReason);
    return frame;
}

detail::ParsedMesh parseByExtension(std::string_view bytes, const std::string& path, const ReadOptions& options) {
    const std::string ext = extensionOf(path);
    if (!options.objGroups.empty() && ext != "obj") fail(path, "groups were requested, but only OBJ files have groups");
    if (ext == "ply") return detail::readPly(bytes, path);
    if (ext == "obj") return detail::readObj(bytes, path, options.objGroups);
    if (ext == "off") return detail::readOff(bytes, path);
    if (ext == "stl") return detail::readStl(bytes, path);
    if (ext == "xyz") return detail::readXyz(bytes, path);
    failUnknownExtension(path, ext, ".ply, .obj, .off, .stl or .xyz");
}

} // namespace

Mesh readMeshFromMemory(std::string_view bytes, const std::string& path, const ReadOptions& options,
                        FileFrame* frameOut) {
    if (bytes.empty()) fail(path, "empty file");
    detail::ParsedMesh parsed = parseByExtension(bytes, path, options);
    handleNonFinite(parsed, path, options.dropNonFinite);
    if (parsed.mesh.positions.empty()) fail(path, "no vertices");
    const FileFrame frame = resolveFrame(parsed.mesh, options, path);
    toMetresZUp(parsed.mesh, frame.units, frame.up);
    if (frameOut) *frameOut = frame;
    return std::move(parsed.mesh);
}

Mesh readMesh(const std::string& path, const ReadOptions& options, FileFrame* frame) {
    const std::string ext = extensionOf(path);
    if (ext != "ply" && ext != "obj" && ext != "off" && ext != "stl" && ext != "xyz")
        failUnknownExtension(path, ext, ".ply, .obj, .off, .stl or .xyz"); // before touching the disk
    const FileBytes file(path);
    return readMeshFromMemory(file.bytes(), path, options, frame);
}

namespace {

void encodeByExtension(const std::string& path, const Mesh& mesh, detail::ByteSink& sink) {
    const std::string ext = extensionOf(path);
    if (ext == "ply") return detail::encodePly(mesh, path, sink);
    if (ext == "obj") return detail::encodeObj(mesh, path, sink);
    if (ext == "stl") return detail::encodeStl(mesh, path, sink);
    failUnknownExtension(path, ext, ".ply, .obj or .stl");
}

} // namespace

std::string writeMeshToMemory(const std::string& path, const Mesh& mesh) {
    detail::ByteSink sink;
    encodeByExtension(path, mesh, sink);
    return sink.take();
}

void writeMesh(const std::string& path, const Mesh& mesh) {
    // The file is opened with the first chunk, so a mesh that cannot be written leaves an
    // existing file untouched.
    std::ofstream out;
    detail::ByteSink sink([&](std::string_view chunk) {
        if (!out.is_open()) {
            out.open(path, std::ios::binary | std::ios::trunc);
            if (!out) fail(path, fmt::format("cannot open for writing ({})", std::strerror(errno)));
        }
        out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
        if (!out) fail(path, "write error (disk full?)");
    });
    encodeByExtension(path, mesh, sink);
    out.close();
    if (!out) fail(path, "write error (disk full?)");
}

void checkBodyExtent(const Mesh& mesh, LengthUnit declared, const std::string& path) {
    if (mesh.positions.empty()) fail(path, "no vertices, so no body extent");
    constexpr double minBody = 0.3, maxBody = 2.6;
    double extent = 0;
    for (int axis = 0; axis < 3; ++axis) {
        const auto [lo, hi] = std::minmax_element(mesh.positions.begin(), mesh.positions.end(),
                                                  [axis](const Vec3f& a, const Vec3f& b) { return a[axis] < b[axis]; });
        extent = std::max(extent, double((*hi)[axis]) - double((*lo)[axis]));
    }
    if (extent >= minBody && extent <= maxBody) return;
    std::string message = fmt::format("extent {:.4g} m with units {} is outside the body range {}-{} m", extent,
                                      lengthUnitName(declared), minBody, maxBody);
    const double fileValue = extent / metresPer(declared); // the extent in the file's numbers
    std::string fits;
    for (LengthUnit unit : {LengthUnit::Millimetre, LengthUnit::Centimetre, LengthUnit::Decimetre, LengthUnit::Metre}) {
        const double metres = fileValue * metresPer(unit);
        if (unit != declared && metres >= minBody && metres <= maxBody)
            fits += fmt::format("{}with units {} it would be {:.4g} m", fits.empty() ? "" : "; ", lengthUnitName(unit),
                                metres);
    }
    fail(path, message + "; " + (fits.empty() ? std::string("no declared units would make it fit") : fits));
}

// Proper rotations (determinant +1, so handedness and winding stay): +y by +90 degrees about x,
// (x, y, z) -> (x, -z, y); +x by the cyclic permutation (y, z, x); the negative axes likewise
// with one more half turn.
Vec3f turnUpToZ(const Vec3f& v, UpAxis up) {
    switch (up) {
    case UpAxis::Y: return {v[0], -v[2], v[1]};
    case UpAxis::NegY: return {v[0], v[2], -v[1]};
    case UpAxis::X: return {v[1], v[2], v[0]};
    case UpAxis::NegX: return {v[1], -v[2], -v[0]};
    case UpAxis::NegZ: return {v[0], -v[1], -v[2]};
    default: return v;
    }
}

Vec3f turnZToUp(const Vec3f& p, UpAxis up) {
    switch (up) {
    case UpAxis::Y: return {p[0], p[2], -p[1]};
    case UpAxis::NegY: return {p[0], -p[2], p[1]};
    case UpAxis::X: return {p[2], p[0], p[1]};
    case UpAxis::NegX: return {-p[2], p[0], -p[1]};
    case UpAxis::NegZ: return {p[0], -p[1], -p[2]};
    default: return p;
    }
}

namespace {

template <typename Enum>
struct EnumName {
    Enum value;
    const char* name;
};

constexpr EnumName<LengthUnit> kLengthUnitNames[] = {{LengthUnit::Millimetre, "mm"},
                                                     {LengthUnit::Centimetre, "cm"},
                                                     {LengthUnit::Decimetre, "dm"},
                                                     {LengthUnit::Metre, "m"},
                                                     {LengthUnit::Auto, "auto"}};
constexpr EnumName<UpAxis> kUpAxisNames[] = {{UpAxis::X, "x"},      {UpAxis::Y, "y"},     {UpAxis::Z, "z"},
                                             {UpAxis::NegX, "-x"},  {UpAxis::NegY, "-y"}, {UpAxis::NegZ, "-z"},
                                             {UpAxis::Auto, "auto"}};

template <typename Enum, std::size_t N>
const char* nameOf(const EnumName<Enum> (&names)[N], Enum value, const char* otherwise) {
    for (const EnumName<Enum>& n : names)
        if (n.value == value) return n.name;
    return otherwise;
}

} // namespace

LengthUnit parseLengthUnit(const std::string& name) {
    for (const EnumName<LengthUnit>& n : kLengthUnitNames)
        if (name == n.name) return n.value;
    throw MeshIoError(fmt::format("unknown length unit '{}' (expected mm, cm, dm, m or auto)", name));
}

const char* lengthUnitName(LengthUnit unit) { return nameOf(kLengthUnitNames, unit, "m"); }

double metresPer(LengthUnit unit) {
    switch (unit) {
    case LengthUnit::Millimetre: return 0.001;
    case LengthUnit::Centimetre: return 0.01;
    case LengthUnit::Decimetre: return 0.1;
    case LengthUnit::Auto: throw MeshIoError("units 'auto' have no scale until they are guessed from a body");
    default: return 1.0;
    }
}

UpAxis parseUpAxis(const std::string& name) {
    std::string n;
    for (char c : name) n += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (n == "auto") return UpAxis::Auto;
    const bool negative = !n.empty() && n[0] == '-';
    if (!n.empty() && (n[0] == '-' || n[0] == '+')) n.erase(0, 1);
    if (n == "x") return negative ? UpAxis::NegX : UpAxis::X;
    if (n == "y") return negative ? UpAxis::NegY : UpAxis::Y;
    if (n == "z") return negative ? UpAxis::NegZ : UpAxis::Z;
    throw MeshIoError(fmt::format("unknown up axis '{}' (expected x, y or z, optionally signed as -y, or auto)", name));
}

const char* upAxisName(UpAxis up) { return nameOf(kUpAxisNames, up, "auto"); }

} // namespace soma::io
