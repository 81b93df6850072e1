#pragma once
/// \file mesh_scalars.h
/// \brief Named per-vertex scalars of a Mesh, and the names several node families share.

#include "io/mesh.h"

#include <string>
#include <vector>

namespace soma::io {

/// The scalar that remeshing leaves on every vertex: 1 on measured skin, 0 on surface invented
/// to fill a hole. Segmentation and measurement read it to flag what crosses a hole.
inline constexpr const char* kMeasuredScalar = "measured";

/// \brief The mesh's scalar `name`, or nullptr when it has none with one value per vertex.
/// \param mesh the mesh
/// \param name the scalar's name (kMeasuredScalar, ...)
/// \return a pointer into mesh.scalars, valid while the mesh's scalars are not changed
inline const std::vector<float>* vertexScalar(const Mesh& mesh, const std::string& name) {
    auto it = mesh.scalars.find(name);
    return it != mesh.scalars.end() && it->second.size() == mesh.vertexCount() ? &it->second : nullptr;
}

} // namespace soma::io
