// The Gaussian kernel's sum as three sparse 1D passes (vdb/detail/kernel_sums.h).
#include "vdb/detail/kernel_sums.h"

#include <algorithm>

namespace soma::vdb::detail {

namespace {

/// choice follows the routes' measured ratio on the unit sphere at s / 4 and on the body at
/// R = 10 cm, 5 mm (docs/apt.md).
constexpr double kPassNsPerTap = 1.0;

/// Leaves a 1D pass of `reach` voxels along `axis` writes: the input leaves' origins grown by
/// whole leaves to either side, sorted, each once.
std::vector<Coord> passOrigins(const std::vector<Coord>& inputs, int axis, int reach) {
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

std::unique_ptr<DoubleTree> convolveAxis(const DoubleTree& in, int axis, const std::vector<double>& w,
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

} // namespace

/// The Gaussian's three passes, then the output leaves (values times `scale`, those above
/// `pruneBelow` active).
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

double passesSumCost(const DoubleTree& splat, int reach) {
    std::vector<Coord> leaves = leafOrigins(splat);
    double outputLeaves = 0;
    for (int axis = 0; axis < 3; ++axis) {
        leaves = passOrigins(leaves, axis, reach);
        outputLeaves += double(leaves.size());
    }
    return kPassNsPerTap * 512.0 * outputLeaves * (2.0 * reach + 1.0);
}

template std::unique_ptr<openvdb::FloatTree>
gaussianPasses<openvdb::FloatTree>(const DoubleTree&, const std::vector<double>&, double, double, NullInterrupter*);
template std::unique_ptr<DoubleTree> gaussianPasses<DoubleTree>(const DoubleTree&, const std::vector<double>&, double,
                                                                double, NullInterrupter*);

} // namespace soma::vdb::detail
