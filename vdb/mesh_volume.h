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
    std::vector<openvdb::Vec3s> points;      ///< metres
    std::vector<openvdb::Vec3I> triangles;   ///< counter-clockwise seen from outside
};

/// The same vertices and triangles in OpenVDB's types and back (other attributes are not carried).
TriangleSoup toSoup(const io::Mesh& mesh);
io::Mesh fromSoup(const TriangleSoup& soup);

/// Signed distance (metres) in a band of `halfWidthVoxels` around a closed mesh, on a grid of
/// `voxelSize` metres with cell-centred sampling. Throws std::invalid_argument on bad sizes.
openvdb::FloatGrid::Ptr meshToSignedDistance(const TriangleSoup& mesh, double voxelSize, double halfWidthVoxels);
/// The same with bands of different widths outside and inside (e.g. an erosion by r needs r / voxel
/// and a few more inside, and only the contouring's 3 outside).
openvdb::FloatGrid::Ptr meshToSignedDistance(const TriangleSoup& mesh, double voxelSize, double exteriorVoxels, double interiorVoxels);

/// The same with every voxel inside the closed mesh active (distance filled in to the deepest
/// point) and a band of `exteriorVoxels` outside.
openvdb::FloatGrid::Ptr meshToFilledSignedDistance(const TriangleSoup& mesh, double voxelSize, double exteriorVoxels);
/// The `isovalue` surface of a scalar grid as triangles; quads are split along the shorter
/// diagonal. `adaptivity` in [0, 1] merges flat regions (0 keeps every voxel face).
TriangleSoup signedDistanceToMesh(const openvdb::FloatGrid& grid, double isovalue, double adaptivity);

/// Boundary edges (used by one triangle only): zero for a closed mesh.
std::size_t countBoundaryEdges(const std::vector<openvdb::Vec3I>& triangles);

} // namespace soma::vdb
