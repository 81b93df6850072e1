// The parameters of the nodes that read a mesh file (mesh_file_params.h).
#include "nodes/io/mesh_file_params.h"

namespace soma::nodes {

namespace {

/// `names`, with "auto" after them (Declared) or before them (Guessed).
std::vector<std::string> withAuto(std::vector<std::string> names, FrameDefault frame) {
    names.insert(frame == FrameDefault::Guessed ? names.begin() : names.end(), "auto");
    return names;
}

} // namespace

void declareMeshFileParams(graph::NodeBuilder& b, FrameDefault frame, const MeshFileDocs& docs) {
    const bool guessed = frame == FrameDefault::Guessed;
    b.path("path").doc(docs.path);
    b.choice("units", guessed ? "auto" : "m", withAuto({"mm", "cm", "dm", "m"}, frame)).doc(docs.units);
    b.choice("up", guessed ? "auto" : "z", withAuto({"x", "y", "z", "-x", "-y", "-z"}, frame)).doc(docs.up);
    b.text("groups", "").doc(docs.groups);
}

io::ReadOptions meshReadOptions(const graph::Params& params) {
    io::ReadOptions options;
    options.units = io::parseLengthUnit(params.text("units"));
    options.up = io::parseUpAxis(params.text("up"));
    options.objGroups = params.list("groups");
    return options;
}

} // namespace soma::nodes
