#pragma once
/// \file mesh_io.h
/// \brief Reading and writing meshes and point clouds by file extension.
///
/// Every reader is strict: a truncated file, an index out of range, a non-finite coordinate or
/// a header that lies about counts throws MeshIoError naming the file, the element and what
/// was expected. Nothing is ever returned partially filled.

#include "io/mesh.h"

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace soma::io {

class MeshIoError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Auto: guessed from the body's height (io/body_frame.h).
enum class LengthUnit { Millimetre, Centimetre, Decimetre, Metre, Auto };
/// The file axis that points up (Y, Z, X: the positive direction); Auto: guessed from the
/// body's shape (io/body_frame.h).
enum class UpAxis { Y, Z, X, NegX, NegY, NegZ, Auto };

struct ReadOptions {
    LengthUnit units = LengthUnit::Metre;  ///< units of the file's coordinates
    UpAxis up = UpAxis::Z;                 ///< the file's up axis; output is always z up, right-handed
    bool dropNonFinite = false;            ///< drop NaN/inf vertices (with a warning) instead of failing
    std::vector<std::string> objGroups;    ///< OBJ only: keep only faces of these groups (empty: all)
};

/// The units and up axis a read used: the declared ones, or the guesses for Auto and why.
struct FileFrame {
    LengthUnit units = LengthUnit::Metre;
    UpAxis up = UpAxis::Z;
    std::string unitsReason = "declared", upReason = "declared";
    bool confident = true; ///< false: a guess had thin margins (see upReason)
};

/// Reads .ply, .obj, .off, .stl or .xyz (chosen by extension, case-insensitive); `frame`, when
/// not null, receives the units and up axis used.
Mesh readMesh(const std::string& path, const ReadOptions& options = {}, FileFrame* frame = nullptr);

/// Same as readMesh on bytes already in memory; `path` picks the format and names the data in
/// messages (used by the fuzzers and by callers that hold the file already).
Mesh readMeshFromMemory(std::string_view bytes, const std::string& path, const ReadOptions& options = {},
                        FileFrame* frame = nullptr);

/// Writes .ply (binary little endian, all attributes), .obj or .stl (binary).
/// Throws MeshIoError for an inconsistent mesh (attribute sizes, indices) or an unknown extension.
void writeMesh(const std::string& path, const Mesh& mesh);

/// The bytes writeMesh would write to `path`.
std::string writeMeshToMemory(const std::string& path, const Mesh& mesh);

/// Throws MeshIoError unless the largest bounding-box extent of `mesh` (already in metres) is a
/// plausible body size, 0.3-2.6 m; the message says which declared units would make it fit.
/// Readers do not call this: non-body meshes are fine to read.
void checkBodyExtent(const Mesh& mesh, LengthUnit declared, const std::string& path);

/// The readers' turn of a file's `up` direction to +z (a proper rotation: handedness and winding
/// stay), and its inverse, which writes a z-up mesh in a file frame.
Vec3f turnUpToZ(const Vec3f& v, UpAxis up);
Vec3f turnZToUp(const Vec3f& v, UpAxis up);

LengthUnit parseLengthUnit(const std::string& name); ///< "mm", "cm", "dm", "m", "auto"; throws otherwise
const char* lengthUnitName(LengthUnit unit);         ///< "mm", "cm", "dm", "m", "auto"
double metresPer(LengthUnit unit);                   ///< throws for Auto
/// "x", "y", "z", each with an optional sign ("-y", "+z"), or "auto" (any case); throws otherwise.
UpAxis parseUpAxis(const std::string& name);
const char* upAxisName(UpAxis up);                   ///< "x", "y", "z", "-x", "-y", "-z", "auto"

} // namespace soma::io
