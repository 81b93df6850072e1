#include "vdb/grid_io.h"

#include <openvdb/tools/Statistics.h>

#include <mutex>
#include <sstream>

namespace soma::vdb {

void initialize() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

void writeGrids(const std::filesystem::path& path, const openvdb::GridCPtrVec& grids,
                const std::map<std::string, std::string>& fileMeta) {
    initialize();
    openvdb::MetaMap meta;
    for (const auto& [key, value] : fileMeta) meta.insertMeta(key, openvdb::StringMetadata(value));
    openvdb::io::File file(path.string());
    file.setCompression(openvdb::io::COMPRESS_BLOSC);
    file.write(grids, meta);
    file.close();
}

openvdb::GridPtrVec readGrids(const std::filesystem::path& path) {
    initialize();
    try {
        openvdb::io::File file(path.string());
        file.open(false); // no delayed loading: the file may be replaced after we return
        openvdb::GridPtrVec grids = *file.getGrids();
        file.close();
        return grids;
    } catch (const openvdb::Exception& e) {
        throw std::runtime_error(path.string() + ": not a readable .vdb file: " + e.what());
    }
}

std::string describeGrids(const std::filesystem::path& path) {
    std::ostringstream out;
    openvdb::GridPtrVec grids = readGrids(path);
    out << path.string() << ": " << grids.size() << " grid" << (grids.size() == 1 ? "" : "s") << "\n";
    for (const openvdb::GridBase::Ptr& grid : grids) {
        openvdb::Vec3d voxel = grid->voxelSize();
        out << "  " << grid->getName() << "  " << grid->valueType() << "  class "
            << openvdb::GridBase::gridClassToString(grid->getGridClass()) << "\n    voxel " << voxel[0] << " x "
            << voxel[1] << " x " << voxel[2] << " m, " << grid->activeVoxelCount() << " active voxels";
        openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
        if (!box.empty()) {
            openvdb::BBoxd world = grid->transform().indexToWorld(box);
            out << ", bounds " << world.min() << " .. " << world.max() << " m";
        }
        if (auto floats = openvdb::GridBase::grid<openvdb::FloatGrid>(grid)) {
            openvdb::math::MinMax<float> range = openvdb::tools::minMax(floats->tree());
            out << "\n    values " << range.min() << " .. " << range.max() << ", background " << floats->background();
        }
        out << "\n";
        for (auto it = grid->beginMeta(); it != grid->endMeta(); ++it)
            if (it->first.rfind("file_", 0) != 0) out << "    " << it->first << " = " << it->second->str() << "\n";
    }
    return out.str();
}

} // namespace soma::vdb
