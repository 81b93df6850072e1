#include "vdb/filter.h"

#include <openvdb/tools/Filter.h>
#include <openvdb/tree/LeafManager.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/Morphology.h>

#include <stdexcept>
#include <vector>

namespace soma::vdb {

namespace {

using openvdb::Coord;
using FloatTree = openvdb::FloatTree;
using FloatLeaf = FloatTree::LeafNodeType;
constexpr int kDim = int(FloatLeaf::DIM);

template <typename Filter>
void apply(Filter& filter, FilterKind kind, int width) {
    switch (kind) {
    case FilterKind::Gaussian: filter.gaussian(width); break;
    case FilterKind::Mean: filter.mean(width); break;
    case FilterKind::Median: filter.median(width); break;
    }
}

/// One pass of tools::Filter's box average along `axis`, with its arithmetic (a float sum from
/// -w to +w, times the float 1 / (2w + 1)), so the values are the same to the bit. tools::Filter
/// reads every one of the 2w + 1 values through a tree accessor; this reads a leaf's lines from
/// its buffer and the neighbour leaves' along the axis once per leaf (CASS smoothing spent 60% of
/// its time in those accessor reads).
void boxPass(openvdb::tree::LeafManager<FloatTree>& leaves, const FloatTree& tree, int axis, int w) {
    const float frac = 1.f / float(2 * w + 1);
    const int steps = (w + kDim - 1) / kDim, pad = steps * kDim, length = kDim + 2 * pad;
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const openvdb::Index stride = openvdb::Index(1) << (3 * (2 - axis)); // along x: 64, y: 8, z: 1
    leaves.foreach ([&](FloatLeaf& leaf, std::size_t index) {
        openvdb::tree::ValueAccessor<const FloatTree> acc(tree);
        // The strip of leaves along the axis: where a neighbour is not a leaf (a tile, or
        // nothing), its values come from the accessor as tools::Filter reads them.
        std::vector<const float*> strip(std::size_t(2 * steps + 1), nullptr);
        for (int s = -steps; s <= steps; ++s) {
            Coord o = leaf.origin();
            o[axis] += s * kDim;
            const FloatLeaf* n = s == 0 ? &leaf : acc.probeConstLeaf(o);
            strip[std::size_t(s + steps)] = n ? n->buffer().data() : nullptr;
        }
        std::vector<float> values(std::size_t(length), 0.f); // one line with its neighbours
        FloatLeaf::Buffer& out = leaves.getBuffer(index, 1);
        const auto& mask = leaf.getValueMask();
        for (int i = 0; i < kDim; ++i)
            for (int j = 0; j < kDim; ++j) {
                int xyz[3];
                xyz[a] = i, xyz[b] = j, xyz[axis] = 0;
                const openvdb::Index first = FloatLeaf::coordToOffset(Coord(xyz[0], xyz[1], xyz[2]));
                bool any = false;
                for (int k = 0; k < kDim; ++k) any |= mask.isOn(first + openvdb::Index(k) * stride);
                if (!any) continue;
                // values[at] is the voxel (at - pad) along the axis from this leaf's line start.
                for (int at = pad - w; at < pad + kDim + w; ++at) {
                    const int k = at % kDim;
                    if (const float* src = strip[std::size_t(at / kDim)]) {
                        values[std::size_t(at)] = src[first + openvdb::Index(k) * stride];
                    } else {
                        Coord c = leaf.origin().offsetBy(xyz[0], xyz[1], xyz[2]);
                        c[axis] += at - pad;
                        values[std::size_t(at)] = acc.getValue(c);
                    }
                }
                for (int k = 0; k < kDim; ++k) {
                    const openvdb::Index n = first + openvdb::Index(k) * stride;
                    if (!mask.isOn(n)) continue;
                    float sum = 0.f;
                    for (int o = -w; o <= w; ++o) sum += values[std::size_t(pad + k + o)];
                    out.setValue(n, sum * frac);
                }
            }
    });
    leaves.swapLeafBuffer(1);
}

/// tools::Filter's mean (X, Z, Y: its pass order) and Gaussian (four of those) on a grid that has
/// no active tiles.
void boxFilter(openvdb::FloatGrid& grid, FilterKind kind, int w) {
    openvdb::tree::LeafManager<FloatTree> leaves(grid.tree(), 1);
    const int rounds = kind == FilterKind::Gaussian ? 4 : 1;
    for (int r = 0; r < rounds; ++r)
        for (int axis : {0, 2, 1}) boxPass(leaves, grid.tree(), axis, w);
}

} // namespace

openvdb::FloatGrid::Ptr filterGrid(const openvdb::FloatGrid& grid, FilterKind kind, int widthVoxels, int iterations,
                                   openvdb::util::NullInterrupter* interrupter) {
    if (widthVoxels < 1 || iterations < 1)
        throw std::invalid_argument("filter width and iterations must be at least 1");
    openvdb::FloatGrid::Ptr result = grid.deepCopy();
    if (grid.getGridClass() == openvdb::GRID_LEVEL_SET) {
        openvdb::tools::LevelSetFilter<openvdb::FloatGrid> filter(*result, interrupter);
        for (int i = 0; i < iterations; ++i) apply(filter, kind, widthVoxels);
        return result;
    }
    openvdb::tools::dilateActiveValues(result->tree(), widthVoxels * iterations, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                       openvdb::tools::EXPAND_TILES);
    if (kind != FilterKind::Median) {
        for (int i = 0; i < iterations; ++i) {
            if (interrupter && interrupter->wasInterrupted()) break;
            boxFilter(*result, kind, widthVoxels);
        }
        return result;
    }
    openvdb::tools::Filter<openvdb::FloatGrid> filter(*result, interrupter);
    filter.setGrainSize(1);
    for (int i = 0; i < iterations; ++i) apply(filter, kind, widthVoxels);
    return result;
}

} // namespace soma::vdb
