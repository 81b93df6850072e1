#pragma once
/// \file vec3.h
/// \brief The adapters between Somagraph's 3-vector types, defined once. Each type has one job:
/// io::Vec3f (std::array<float, 3>, io/mesh.h) stores mesh positions and normals;
/// openvdb::Vec3d is the one computation type (hw's sdf::Vec3 is openvdb::Vec3d; openvdb::Vec3s
/// only where OpenVDB's tools take floats); Eigen::Vector3d is for linear algebra. Code computes
/// in openvdb::Vec3d and converts only at the edges, through these functions. Each copies the
/// three components in order: float to double is exact, double to float rounds as a
/// static_cast<float> does.

#include "io/mesh.h"

#include <Eigen/Core>
#include <openvdb/Types.h>

namespace soma::geometry {

/// \brief A stored (float) point or normal as the computation type, exactly.
inline openvdb::Vec3d toVec3d(const io::Vec3f& p) { return openvdb::Vec3d(p[0], p[1], p[2]); }
/// \brief A linear-algebra vector as the computation type.
inline openvdb::Vec3d toVec3d(const Eigen::Vector3d& p) { return openvdb::Vec3d(p[0], p[1], p[2]); }
/// \brief A stored (float) point or normal as OpenVDB's single-precision vector, exactly.
inline openvdb::Vec3s toVec3s(const io::Vec3f& p) { return openvdb::Vec3s(p[0], p[1], p[2]); }
/// \brief A computed point for storage, each component rounded to float.
inline io::Vec3f toVec3f(const openvdb::Vec3d& p) {
    return {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])};
}
/// \brief OpenVDB's single-precision vector for storage, exactly.
inline io::Vec3f toVec3f(const openvdb::Vec3s& p) { return {p[0], p[1], p[2]}; }
/// \brief A linear-algebra vector for storage, each component rounded to float.
inline io::Vec3f toVec3f(const Eigen::Vector3d& p) {
    return {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])};
}
/// \brief The computation type as a linear-algebra vector.
inline Eigen::Vector3d toEigen(const openvdb::Vec3d& p) { return Eigen::Vector3d(p[0], p[1], p[2]); }
/// \brief A stored (float) point or normal as a linear-algebra vector, exactly.
inline Eigen::Vector3d toEigen(const io::Vec3f& p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

} // namespace soma::geometry
