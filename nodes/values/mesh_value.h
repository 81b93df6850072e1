#pragma once
/// \file mesh_value.h
/// \brief The Mesh port value (a triangle mesh or point cloud); on disk, binary PLY.

#include "graph/value.h"
#include "io/mesh.h"

namespace soma::nodes {

class MeshValue : public graph::NamedValue<MeshValue> {
public:
    static constexpr const char* kTypeName = "Mesh";
    explicit MeshValue(io::Mesh mesh) : mesh_(std::move(mesh)) {}
    const io::Mesh& mesh() const { return mesh_; }

    graph::Hash128 contentHash() const override;
    std::size_t byteSize() const override;
    std::string summary() const override;

private:
    io::Mesh mesh_;
};

graph::ValueType meshValueType();

} // namespace soma::nodes
