#include "vdb/filter.h"

#include <openvdb/tools/Filter.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/Morphology.h>

#include <stdexcept>

namespace soma::vdb {

namespace {

template <typename Filter>
void apply(Filter& filter, FilterKind kind, int width) {
    switch (kind) {
    case FilterKind::Gaussian: filter.gaussian(width); break;
    case FilterKind::Mean: filter.mean(width); break;
    case FilterKind::Median: filter.median(width); break;
    }
}

} // namespace

openvdb::FloatGrid::Ptr filterGrid(const openvdb::FloatGrid& grid, FilterKind kind, int widthVoxels, int iterations,
                                   openvdb::util::NullInterrupter* interrupter) {
    if (widthVoxels < 1 || iterations < 1) throw std::invalid_argument("filter width and iterations must be at least 1");
    openvdb::FloatGrid::Ptr result = grid.deepCopy();
    if (grid.getGridClass() == openvdb::GRID_LEVEL_SET) {
        openvdb::tools::LevelSetFilter<openvdb::FloatGrid> filter(*result, interrupter);
        for (int i = 0; i < iterations; ++i) apply(filter, kind, widthVoxels);
        return result;
    }
    openvdb::tools::dilateActiveValues(result->tree(), widthVoxels * iterations, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                       openvdb::tools::EXPAND_TILES);
    openvdb::tools::Filter<openvdb::FloatGrid> filter(*result, interrupter);
    filter.setGrainSize(1);
    for (int i = 0; i < iterations; ++i) apply(filter, kind, widthVoxels);
    return result;
}

} // namespace soma::vdb
