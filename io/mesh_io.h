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
    LengthUnit units = LengthUnit::Metre; ///< units of the file's coordinates
    UpAxis up = UpAxis::Z;                ///< the file's up axis; output is always z up, right-handed
    bool dropNonFinite = false;           ///< drop NaN/inf vertices (with a warning) instead of failing
    std::vector<std::string> objGroups;   ///< OBJ only: keep only faces of these groups (empty: all)
};

/// The units and up axis a read used: the declared ones, or the guesses for Auto and why.
struct FileFrame {
    LengthUnit units = LengthUnit::Metre;
    UpAxis up = UpAxis::Z;
    std::string unitsReason = "declared", upReason = "declared";
    bool confident = true; ///< false: a guess had thin margins (see upReason)
};

/// \brief Reads .ply, .obj, .off, .stl or .xyz (chosen by extension, case-insensitive) into
/// metres, z up. Regular files are memory-mapped, other files read whole.
/// \param path    the file; its extension picks the reader
/// \param options the file's units and up axis (declared or Auto), non-finite handling, OBJ groups
/// \param frame   receives the units and up axis used, and why, when not null
/// \throw MeshIoError for an unknown extension (before the file is opened), a file that cannot be
///        opened or read, an empty file, no vertices, a malformed file, a non-finite coordinate
///        (unless options.dropNonFinite), OBJ groups asked of another format, or an Auto guess
///        that fails (io/body_frame.h)
Mesh readMesh(const std::string& path, const ReadOptions& options = {}, FileFrame* frame = nullptr);

/// \brief Same as readMesh on bytes already in memory (used by the fuzzers and by callers that
/// hold the file already).
/// \param bytes   the whole file
/// \param path    picks the format by its extension and names the data in messages; not opened
/// \param options as for readMesh
/// \param frame   receives the units and up axis used, and why, when not null
/// \throw MeshIoError as readMesh does, bar the open and read errors
Mesh readMeshFromMemory(std::string_view bytes, const std::string& path, const ReadOptions& options = {},
                        FileFrame* frame = nullptr);

/// \brief Writes .ply (binary little endian, all attributes), .obj or .stl (binary), in pieces of
/// about 1 MB. The mesh is checked before the file is opened, so a mesh that cannot be written
/// leaves an existing file untouched.
/// \param path the file, replaced in place (not atomically); its extension picks the format
/// \param mesh metres, z up, written as they are
/// \throw MeshIoError for an unknown extension, a mesh without vertices, an inconsistent mesh
///        (attribute sizes, indices out of range), a scalar name PLY cannot hold, a point cloud
///        as STL, or a file that cannot be opened or written
void writeMesh(const std::string& path, const Mesh& mesh);

/// \brief The bytes writeMesh would write to `path`.
/// \param path only its extension is used (the format); nothing is written
/// \param mesh metres, z up
/// \throw MeshIoError as writeMesh does, bar the file errors
std::string writeMeshToMemory(const std::string& path, const Mesh& mesh);

/// \brief Checks that the largest bounding-box extent of `mesh` (already in metres) is a
/// plausible body size, 0.3-2.6 m. Readers do not call this: non-body meshes are fine to read.
/// \param mesh     the mesh as read, metres
/// \param declared the units it was read with (mm, cm, dm or m), for the message's suggestions
/// \param path     names the file in the message
/// \throw MeshIoError for a mesh without vertices or outside the range; the message says which
///        other declared units would make it fit
void checkBodyExtent(const Mesh& mesh, LengthUnit declared, const std::string& path);

/// \brief The readers' turn of a file's `up` direction to +z (a proper rotation: handedness and
/// winding stay).
/// \param v  a position or normal in the file's frame
/// \param up the file's up axis; Z and Auto leave v as it is
Vec3f turnUpToZ(const Vec3f& v, UpAxis up);
/// \brief The inverse of turnUpToZ, which writes a z-up mesh in a file frame.
/// \param v  a position or normal, z up
/// \param up the file's up axis; Z and Auto leave v as it is
Vec3f turnZToUp(const Vec3f& v, UpAxis up);

/// \brief The unit a name stands for (case-sensitive).
/// \param name "mm", "cm", "dm", "m" or "auto"
/// \throw MeshIoError for any other name
LengthUnit parseLengthUnit(const std::string& name); ///< "mm", "cm", "dm", "m", "auto"; throws otherwise
/// \brief The unit's short name, as parseLengthUnit reads it.
/// \param unit any unit
const char* lengthUnitName(LengthUnit unit); ///< "mm", "cm", "dm", "m", "auto"
/// \brief Metres in one of `unit` (0.001 for mm).
/// \param unit mm, cm, dm or m
/// \throw MeshIoError for LengthUnit::Auto
double metresPer(LengthUnit unit); ///< throws for Auto
/// \brief The up axis a name stands for.
/// \param name "x", "y", "z", each with an optional sign ("-y", "+z"), or "auto" (any case)
/// \throw MeshIoError for any other name
UpAxis parseUpAxis(const std::string& name);
/// \brief The axis's name, as parseUpAxis reads it.
/// \param up any axis
const char* upAxisName(UpAxis up); ///< "x", "y", "z", "-x", "-y", "-z", "auto"

} // namespace soma::io
