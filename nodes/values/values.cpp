#include "nodes/values/grid_value.h"
#include "nodes/values/mesh_value.h"

#include "graph/node.h"
#include "io/mesh_io.h"
#include "vdb/grid_io.h"

#include <fmt/format.h>

#include <sstream>

namespace soma::nodes {

namespace fs = std::filesystem;
using graph::Hash128;
using graph::Hasher;

template <typename T>
static void hashArray(Hasher& h, const std::vector<T>& items) {
    h.field(static_cast<std::uint64_t>(items.size())).bytes(items.data(), items.size() * sizeof(T));
}

Hash128 MeshValue::contentHash() const {
    Hasher h;
    hashArray(h, mesh_.positions);
    hashArray(h, mesh_.triangles);
    hashArray(h, mesh_.normals);
    hashArray(h, mesh_.gray);
    hashArray(h, mesh_.labels);
    for (const auto& [name, values] : mesh_.scalars) h.field(name), hashArray(h, values);
    return h.digest();
}

std::size_t MeshValue::byteSize() const {
    std::size_t bytes = sizeof(*this) + mesh_.positions.size() * sizeof(io::Vec3f) +
                        mesh_.triangles.size() * sizeof(io::Triangle) + mesh_.normals.size() * sizeof(io::Vec3f) +
                        mesh_.gray.size() * sizeof(float) + mesh_.labels.size() * sizeof(std::int32_t);
    for (const auto& [name, values] : mesh_.scalars) bytes += values.size() * sizeof(float);
    return bytes;
}

std::string MeshValue::summary() const {
    return fmt::format("{} vertices, {} triangles", mesh_.vertexCount(), mesh_.triangleCount());
}

graph::ValueType meshValueType() {
    return graph::oneFileValueType<MeshValue>(
        "triangle mesh or point cloud, metres, z up; binary PLY", ".ply",
        [](const MeshValue& value, const fs::path& file) { io::writeMesh(file.string(), value.mesh()); },
        [](const fs::path& file) {
        try {
            return std::make_shared<MeshValue>(io::readMesh(file.string()));
        } catch (const std::exception& e) {
            throw graph::ValueLoadError(e.what());
        }
        });
}

GridValue::GridValue(openvdb::GridBase::ConstPtr grid) : grid_(std::move(grid)) {
    if (!grid_) throw std::invalid_argument("GridValue needs a grid");
}

openvdb::FloatGrid::ConstPtr GridValue::floatGrid() const {
    auto floats = openvdb::GridBase::constGrid<openvdb::FloatGrid>(grid_);
    if (!floats)
        throw graph::NodeError("expected a float grid, got '" + grid_->getName() + "' of type " + grid_->valueType());
    return floats;
}

// Topology, voxel values, transform and metadata, written the way a .vdb file stores them
// but without the file header, whose random UUID would make the hash differ on every write.
Hash128 GridValue::contentHash() const {
    std::ostringstream bytes(std::ios::binary);
    grid_->writeTopology(bytes);
    grid_->writeBuffers(bytes);
    grid_->transform().write(bytes);
    static_cast<const openvdb::MetaMap&>(*grid_).writeMeta(bytes);
    bytes << grid_->getName() << grid_->type();
    std::string text = bytes.str();
    return graph::hashBytes(text.data(), text.size());
}

std::size_t GridValue::byteSize() const { return static_cast<std::size_t>(grid_->memUsage()); }

std::string GridValue::summary() const {
    return fmt::format("{} '{}', {} active voxels of {} m", grid_->valueType(), grid_->getName(),
                       grid_->activeVoxelCount(), grid_->voxelSize()[0]);
}

graph::ValueType gridValueType() {
    return graph::oneFileValueType<GridValue>(
        "one OpenVDB grid with name and provenance metadata; .vdb", ".vdb",
        [](const GridValue& value, const fs::path& file) { vdb::writeGrids(file, {value.grid()}); },
        [](const fs::path& file) {
        try {
            openvdb::GridPtrVec grids = vdb::readGrids(file);
            if (grids.size() != 1) throw graph::ValueLoadError(fmt::format("expected 1 grid, found {}", grids.size()));
            return std::make_shared<GridValue>(grids.front());
        } catch (const graph::ValueLoadError&) {
            throw;
        } catch (const std::exception& e) {
            throw graph::ValueLoadError(e.what());
        }
        });
}

void stampProvenance(openvdb::GridBase& grid, const graph::ComputeContext& context) {
    grid.insertMeta("soma_node", openvdb::StringMetadata(context.nodeId()));
    grid.insertMeta("soma_node_type",
                    openvdb::StringMetadata(context.type().name + " v" + std::to_string(context.type().version)));
    grid.insertMeta("soma_params", openvdb::StringMetadata(context.paramsText()));
    grid.insertMeta("soma_cache_key", openvdb::StringMetadata(context.cacheKey()));
    grid.insertMeta("soma_units", openvdb::StringMetadata("m"));
}

} // namespace soma::nodes
