#pragma once
/// \file mesh_volume.h
/// \brief Triangle mesh <-> narrow-band signed distance grid, via OpenVDB's MeshToVolume and
/// VolumeToMesh, with the conventions Somagraph relies on: metres, negative inside, and
/// output triangles wound counter-clockwise seen from outside.

#include "io/mesh.h"

#include <openvdb/openvdb.h>

#include <vector>

namespace soma::vdb {

struct TriangleSoup {
    std::vector<openvdb::Vec3s> points;    ///< metres
    std::vector<openvdb::Vec3I> triangles; ///< counter-clockwise seen from outside
};

/// \brief The same vertices and triangles in OpenVDB's types (other attributes are not carried).
/// \param mesh positions in metres and their triangles (a point cloud gives no triangles)
TriangleSoup toSoup(const io::Mesh& mesh);
/// \brief The soup as an io::Mesh: positions and triangles only, no attributes.
/// \param soup points in metres and their triangles
io::Mesh fromSoup(const TriangleSoup& soup);

/// \brief Signed distance (metres, negative inside) in a band of `halfWidthVoxels` around a
/// closed mesh, on a grid of `voxelSize` metres whose voxel (0, 0, 0) is centred on the origin.
/// The grid is a level set (GRID_LEVEL_SET), background the exterior band width in metres.
/// \param mesh            a closed, consistently wound triangle mesh, metres
/// \param voxelSize       metres, positive
/// \param halfWidthVoxels the band's half width on each side, voxels (at least 1)
/// \throw std::invalid_argument for a voxel size that is not positive, a band below 1 voxel, or
///        a mesh without triangles
openvdb::FloatGrid::Ptr meshToSignedDistance(const TriangleSoup& mesh, double voxelSize, double halfWidthVoxels);
/// \brief The same with bands of different widths outside and inside (e.g. an erosion by r needs
/// r / voxel and a few more inside, and only the contouring's 3 outside).
/// \param mesh           a closed, consistently wound triangle mesh, metres
/// \param voxelSize      metres, positive
/// \param exteriorVoxels the band outside the surface, voxels (at least 1)
/// \param interiorVoxels the band inside the surface, voxels (at least 1)
/// \throw std::invalid_argument as the overload above
openvdb::FloatGrid::Ptr meshToSignedDistance(const TriangleSoup& mesh, double voxelSize, double exteriorVoxels,
                                             double interiorVoxels);

/// \brief The same with every voxel inside the closed mesh active (distance filled in to the
/// deepest point) and a band of `exteriorVoxels` outside.
/// \param mesh           a closed, consistently wound triangle mesh, metres
/// \param voxelSize      metres, positive
/// \param exteriorVoxels the band outside the surface, voxels (at least 1)
/// \throw std::invalid_argument as meshToSignedDistance
openvdb::FloatGrid::Ptr meshToFilledSignedDistance(const TriangleSoup& mesh, double voxelSize, double exteriorVoxels);
/// \brief The `isovalue` surface of a scalar grid as triangles (tools::volumeToMesh), wound
/// counter-clockwise seen from outside (from the side of values above `isovalue`); quads are
/// split along the shorter diagonal.
/// \param grid       a scalar grid, usually a signed distance in metres
/// \param isovalue   the value of the surface, in the grid's value units (0 for the zero level set)
/// \param adaptivity in [0, 1]: merges flat regions (0 keeps every voxel face)
/// \return points in metres (world space) and triangles; empty when the grid never crosses
///         `isovalue`
TriangleSoup signedDistanceToMesh(const openvdb::FloatGrid& grid, double isovalue, double adaptivity);

/// \brief Boundary edges (used by one triangle only): zero for a closed mesh. Triangles with a
/// repeated corner are not counted (geometry/mesh_topology.h).
/// \param triangles the triangle list
std::size_t countBoundaryEdges(const std::vector<openvdb::Vec3I>& triangles);

} // namespace soma::vdb
