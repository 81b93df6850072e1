#pragma once
/// \file mesh_file_params.h
/// \brief The parameters of the nodes that read a mesh file (io.read_mesh, acquire.file): the
/// file, the frame it was written in (units and up axis, declared or guessed from the body) and
/// the OBJ groups to keep.

#include "graph/node.h"
#include "io/mesh_io.h"

namespace soma::nodes {

/// The frame a node reads a file in when the pipeline names none.
enum class FrameDefault {
    Declared, ///< metres, z up; "auto" (guess) is the last choice
    Guessed,  ///< "auto" for both, the first choice
};

/// One node's docs of the four parameters.
struct MeshFileDocs {
    const char* path;
    const char* units;
    const char* up;
    const char* groups;
};

/// \brief Declares `path` (the file), `units` (mm, cm, dm, m or auto), `up` (x, y, z, -x, -y, -z
/// or auto) and `groups` (OBJ groups to keep, comma-separated; empty keeps all), in this order.
/// \param b     the node's builder
/// \param frame the defaults of `units` and `up`, and where "auto" stands among their choices
/// \param docs  each parameter's doc
void declareMeshFileParams(graph::NodeBuilder& b, FrameDefault frame, const MeshFileDocs& docs);

/// \brief What declareMeshFileParams's parameters ask of the reader: the units, the up axis and
/// the OBJ groups (the non-empty comma-separated names); the other options keep their defaults.
/// \param params the node's parameters
/// \throw io::MeshIoError for a unit or axis name the reader does not know
io::ReadOptions meshReadOptions(const graph::Params& params);

} // namespace soma::nodes
