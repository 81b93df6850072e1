#include "vdb/mesh_volume.h"
#include "geometry/mesh_topology.h"
#include "geometry/vec3.h"

#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace soma::vdb {

TriangleSoup toSoup(const io::Mesh& mesh) {
    TriangleSoup soup;
    soup.points.reserve(mesh.vertexCount());
    for (const io::Vec3f& p : mesh.positions) soup.points.push_back(geometry::toVec3s(p));
    soup.triangles.reserve(mesh.triangleCount());
    for (const io::Triangle& t : mesh.triangles) soup.triangles.emplace_back(t[0], t[1], t[2]);
    return soup;
}

io::Mesh fromSoup(const TriangleSoup& soup) {
    io::Mesh mesh;
    mesh.positions.reserve(soup.points.size());
    for (const openvdb::Vec3s& p : soup.points) mesh.positions.push_back(geometry::toVec3f(p));
    mesh.triangles.reserve(soup.triangles.size());
    for (const openvdb::Vec3I& t : soup.triangles) mesh.triangles.push_back({t[0], t[1], t[2]});
    return mesh;
}

namespace {

openvdb::FloatGrid::Ptr signedDistance(const TriangleSoup& mesh, double voxelSize, float exteriorVoxels,
                                       float interiorVoxels) {
    if (!(voxelSize > 0)) throw std::invalid_argument("voxel size must be positive");
    if (!(exteriorVoxels >= 1) || !(interiorVoxels >= 1))
        throw std::invalid_argument("narrow-band half width must be at least 1 voxel");
    if (mesh.triangles.empty()) throw std::invalid_argument("mesh has no triangles");
    auto transform = openvdb::math::Transform::createLinearTransform(voxelSize);
    // MeshToVolume works in index space; the transform maps voxel centres to metres.
    std::vector<openvdb::Vec3s> indexPoints(mesh.points.size());
    std::transform(mesh.points.begin(), mesh.points.end(), indexPoints.begin(),
                   [&](const openvdb::Vec3s& p) { return openvdb::Vec3s(transform->worldToIndex(p)); });
    openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(indexPoints, mesh.triangles);
    auto grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *transform, exteriorVoxels, interiorVoxels);
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    return grid;
}

} // namespace

openvdb::FloatGrid::Ptr meshToSignedDistance(const TriangleSoup& mesh, double voxelSize, double halfWidthVoxels) {
    return signedDistance(mesh, voxelSize, static_cast<float>(halfWidthVoxels), static_cast<float>(halfWidthVoxels));
}

openvdb::FloatGrid::Ptr meshToSignedDistance(const TriangleSoup& mesh, double voxelSize, double exteriorVoxels,
                                             double interiorVoxels) {
    return signedDistance(mesh, voxelSize, static_cast<float>(exteriorVoxels), static_cast<float>(interiorVoxels));
}

openvdb::FloatGrid::Ptr meshToFilledSignedDistance(const TriangleSoup& mesh, double voxelSize, double exteriorVoxels) {
    // MeshToVolume fills the whole interior when its interior band is the largest float.
    return signedDistance(mesh, voxelSize, static_cast<float>(exteriorVoxels), std::numeric_limits<float>::max());
}

TriangleSoup signedDistanceToMesh(const openvdb::FloatGrid& grid, double isovalue, double adaptivity) {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(grid, points, triangles, quads, isovalue, adaptivity);
    TriangleSoup soup{std::move(points), {}};
    soup.triangles.reserve(triangles.size() + 2 * quads.size());
    // OpenVDB winds its polygons clockwise seen from outside a level set: reverse them.
    for (const openvdb::Vec3I& t : triangles) soup.triangles.emplace_back(t[0], t[2], t[1]);
    for (const openvdb::Vec4I& q : quads) {
        const auto& p = soup.points;
        bool splitAC = (p[q[0]] - p[q[2]]).lengthSqr() <= (p[q[1]] - p[q[3]]).lengthSqr();
        if (splitAC) {
            soup.triangles.emplace_back(q[0], q[2], q[1]);
            soup.triangles.emplace_back(q[0], q[3], q[2]);
        } else {
            soup.triangles.emplace_back(q[0], q[3], q[1]);
            soup.triangles.emplace_back(q[1], q[3], q[2]);
        }
    }
    return soup;
}

std::size_t countBoundaryEdges(const std::vector<openvdb::Vec3I>& triangles) {
    return geometry::countOpenEdges(geometry::countEdgeUses(triangles)).boundary;
}

} // namespace soma::vdb
