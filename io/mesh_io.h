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

enum class LengthUnit { Millimetre, Centimetre, Decimetre, Metre };
enum class UpAxis { Y, Z };

struct ReadOptions {
    LengthUnit units = LengthUnit::Metre;  ///< units of the file's coordinates
    UpAxis up = UpAxis::Z;                 ///< the file's up axis; output is always z up
    bool dropNonFinite = false;            ///< drop NaN/inf vertices (with a warning) instead of failing
    std::vector<std::string> objGroups;    ///< OBJ only: keep only faces of these groups (empty: all)
};

/// Reads .ply, .obj, .off, .stl or .xyz (chosen by extension, case-insensitive).
Mesh readMesh(const std::string& path, const ReadOptions& options = {});

/// Same as readMesh on bytes already in memory; `path` picks the format and names the data in
/// messages (used by the fuzzers and by callers that hold the file already).
Mesh readMeshFromMemory(std::string_view bytes, const std::string& path, const ReadOptions& options = {});

/// Writes .ply (binary little endian, all attributes), .obj or .stl (binary).
/// Throws MeshIoError for an inconsistent mesh (attribute sizes, indices) or an unknown extension.
void writeMesh(const std::string& path, const Mesh& mesh);

/// The bytes writeMesh would write to `path`.
std::string writeMeshToMemory(const std::string& path, const Mesh& mesh);

/// Throws MeshIoError unless the largest bounding-box extent of `mesh` (already in metres) is a
/// plausible body size, 0.3-2.6 m; the message says which declared units would make it fit.
/// Readers do not call this: non-body meshes are fine to read.
void checkBodyExtent(const Mesh& mesh, LengthUnit declared, const std::string& path);

LengthUnit parseLengthUnit(const std::string& name); ///< "mm", "cm", "dm", "m"; throws otherwise
const char* lengthUnitName(LengthUnit unit);         ///< "mm", "cm", "dm", "m"
double metresPer(LengthUnit unit);
UpAxis parseUpAxis(const std::string& name);         ///< "y" or "z" (either case); throws otherwise

} // namespace soma::io
