#pragma once
/// \file gaussian_passes.h
/// \brief The Gaussian kernel's sum as three sparse 1D passes, one per axis, for the area
/// projection transform (vdb/detail/kernel_sums.h has the other routes). Internal to
/// vdb/area_projection.cpp and compiled in its unit. As a unit of their own the same code ran
/// 9% slower (bench_apt BM_Mapt10Radii/4/2, alternating runs on the 2-core machine: 816-824 ms
/// against 747-765 ms for the code before the split); compiled here it runs as before the split
/// (485-532 ms against 486-539 ms).

#include "vdb/detail/kernel_sums.h"

#include <algorithm>

namespace soma::vdb::detail {

/// The Gaussian's passes per tap (one multiply-add of a gathered input), ns, set so that the
/// choice follows the routes' measured ratio on the unit sphere at s / 4 and on the body at
/// R = 10 cm, 5 mm (docs/apt.md).
constexpr double kPassNsPerTap = 1.0;

/// Leaves a 1D pass of `reach` voxels along `axis` writes: the input leaves' origins grown by
/// whole leaves to either side, sorted, each once.
inline std::vector<Coord> passOrigins(const std::vector<Coord>& inputs, int axis, int reach) {
    const int steps = (reach + kLeafDim - 1) / kLeafDim;
    std::vector<Coord> origins;
    origins.reserve(inputs.size() * std::size_t(2 * steps + 1));
    for (const Coord& input : inputs)
        for (int s = -steps; s <= steps; ++s) {
            Coord o = input;
            o[axis] += s * kLeafDim;
            origins.push_back(o);
        }
    std::sort(origins.begin(), origins.end(), [](const Coord& a, const Coord& b) { return a < b; });
    origins.erase(std::unique(origins.begin(), origins.end()), origins.end());
    return origins;
}

inline std::unique_ptr<DoubleTree> convolveAxis(const DoubleTree& in, int axis, const std::vector<double>& w,
                                                NullInterrupter* interrupter) {
    const int reach = static_cast<int>(w.size()) - 1;
    const int steps = (reach + kLeafDim - 1) / kLeafDim;
    const std::vector<Coord> origins = passOrigins(leafOrigins(in), axis, reach);
    const int len = kLeafDim + 2 * steps * kLeafDim;
    auto fill = [&](const Coord& origin, double(&out)[512]) {
        // The strip of input leaves along the axis, copied into 64 lines of `len` values.
        std::vector<double> strip(std::size_t(64) * len, 0.0);
        bool any = false;
        openvdb::tree::ValueAccessor<const DoubleTree> acc(in);
        for (int s = -steps; s <= steps; ++s) {
            Coord o = origin;
            o[axis] += s * kLeafDim;
            const auto* leaf = acc.probeConstLeaf(o);
            if (!leaf) continue;
            any = true;
            const double* values = leaf->buffer().data();
            for (int n = 0; n < 512; ++n) {
                int xyz[3] = {n >> 6, (n >> 3) & 7, n & 7};
                int along = xyz[axis] + (s + steps) * kLeafDim;
                int a = (axis + 1) % 3, b = (axis + 2) % 3;
                strip[std::size_t(xyz[a] * 8 + xyz[b]) * len + along] = values[n];
            }
        }
        if (!any) return false;
        for (int n = 0; n < 512; ++n) {
            int xyz[3] = {n >> 6, (n >> 3) & 7, n & 7};
            int a = (axis + 1) % 3, b = (axis + 2) % 3;
            const double* line = &strip[std::size_t(xyz[a] * 8 + xyz[b]) * len + xyz[axis] + steps * kLeafDim];
            double sum = w[0] * line[0];
            for (int k = 1; k <= reach; ++k) sum += w[std::size_t(k)] * (line[k] + line[-k]);
            out[n] = sum;
        }
        return true;
    };
    return buildLeaves<DoubleTree>(origins, 1.0, 0.0, interrupter, fill);
}

/// \brief The Gaussian's three passes of the 1D kernel `w` (w[0] at 0, w[k] at +-k), then the output
/// leaves (values times `scale`, those above `pruneBelow` active).
/// \param splat       projected area, m^2 per voxel
/// \param w           the 1D kernel's weights at offsets 0..reach
/// \param scale       multiplies every sum
/// \param pruneBelow  output units, >= 0; 0 keeps every positive voxel
/// \param interrupter polled once per task; null: never interrupted
/// \throw vdb::Interrupted when the interrupter asks
template <typename TreeT>
std::unique_ptr<TreeT> gaussianPasses(const DoubleTree& splat, const std::vector<double>& w, double scale,
                                      double pruneBelow, NullInterrupter* interrupter) {
    std::unique_ptr<DoubleTree> pass = convolveAxis(splat, 0, w, interrupter);
    pass = convolveAxis(*pass, 1, w, interrupter);
    pass = convolveAxis(*pass, 2, w, interrupter);
    const DoubleTree& last = *pass;
    return buildLeaves<TreeT>(leafOrigins(last), scale, pruneBelow, interrupter,
                              [&](const Coord& origin, double(&out)[512]) {
        const auto* leaf = last.probeConstLeaf(origin);
        for (int n = 0; n < 512; ++n)
            out[n] = leaf->isValueOn(openvdb::Index(n)) ? leaf->getValue(openvdb::Index(n)) : 0.0;
        return true;
    });
}

/// \brief The Gaussian's passes, ns: each voxel of a pass's output leaves gathers 2 reach + 1
/// inputs; the outputs are the leaves the passes write along x, then y, then z.
/// \param splat the splat tree
/// \param reach the 1D kernel's reach, voxels
inline double passesSumCost(const DoubleTree& splat, int reach) {
    std::vector<Coord> leaves = leafOrigins(splat);
    double outputLeaves = 0;
    for (int axis = 0; axis < 3; ++axis) {
        leaves = passOrigins(leaves, axis, reach);
        outputLeaves += double(leaves.size());
    }
    return kPassNsPerTap * 512.0 * outputLeaves * (2.0 * reach + 1.0);
}

} // namespace soma::vdb::detail
