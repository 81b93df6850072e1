// The sphere kernel's direct sum: the ball's stencil, the splat grouped by leaf columns, and one
// task per output column of leaves (vdb/detail/kernel_sums.h).
#include "vdb/detail/kernel_sums.h"
#include "geometry/constants.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>

namespace soma::vdb::detail {

using soma::geometry::kPi;

namespace {

/// Length of [lo, hi] inside [-h, h].
double overlap(double lo, double hi, double h) { return std::max(0.0, std::min(hi, h) - std::max(lo, -h)); }

} // namespace

BallStencil makeBallStencil(double rho) {
    BallStencil stencil;
    stencil.reach = static_cast<int>(std::ceil(rho + 0.5));
    const int reach = stencil.reach, span = 2 * reach + 1;
    stencil.rows.resize(std::size_t(span) * span);
    constexpr int kSub = 16; // sub-samples per axis across a row cell; x is integrated exactly
    const double rho2 = rho * rho;
    // A ball smaller than a voxel fits inside the cell of a sample that sits at its centre; dividing
    // by the ball's volume then makes that sample count fully, as a count of samples per voxel would.
    const double norm = 1.0 / std::min(1.0, 4.0 / 3.0 * kPi * rho * rho * rho);
    // Rows are symmetric in dy and dz; fill one octant and mirror.
    for (int dy = 0; dy <= reach; ++dy) {
        for (int dz = 0; dz <= reach; ++dz) {
            // Nearest point of the row's cross-section square to the axis.
            double ny = std::max(0.0, dy - 0.5), nz = std::max(0.0, dz - 0.5);
            if (ny * ny + nz * nz >= rho2) continue;
            double fy = dy + 0.5, fz = dz + 0.5; // farthest corner of the cross-section
            BallStencil::Row row;
            for (int dx = 0; dx <= reach; ++dx) {
                double nx = std::max(0.0, dx - 0.5), fx = dx + 0.5;
                if (nx * nx + ny * ny + nz * nz >= rho2) break; // this cell and all beyond are outside
                double w;
                if (fx * fx + fy * fy + fz * fz <= rho2) {
                    w = 1.0;
                } else {
                    double sum = 0.0;
                    for (int a = 0; a < kSub; ++a) {
                        double y = dy - 0.5 + (a + 0.5) / kSub;
                        for (int b = 0; b < kSub; ++b) {
                            double z = dz - 0.5 + (b + 0.5) / kSub;
                            double h2 = rho2 - y * y - z * z;
                            if (h2 > 0) sum += overlap(dx - 0.5, dx + 0.5, std::sqrt(h2));
                        }
                    }
                    w = sum / (kSub * kSub);
                }
                if (w == 1.0 && row.interior == dx - 1) row.interior = dx;
                row.weight.push_back(w);
            }
            while (!row.weight.empty() && row.weight.back() <= 0.0) row.weight.pop_back();
            if (row.weight.empty()) continue;
            if (norm != 1.0) {
                row.interior = -1;
                for (double& w : row.weight) w *= norm;
            }
            for (int sy : {-1, 1})
                for (int sz : {-1, 1}) stencil.rows[std::size_t((sy * dy + reach) * span + (sz * dz + reach))] = row;
        }
    }
    return stencil;
}

namespace {

/// The non-zero voxels of a splat, grouped by the x-column of leaves (fixed leaf y and z) they
/// sit in, with their mass also in fixed point: interior runs are summed as integers, so a
/// difference array that spans a whole column cancels exactly (in doubles, +m then -m many cells
/// later leaves round-off that would make voxels outside the kernel support non-zero).
struct SplatColumns {
    struct Voxel {
        Coord ijk;
        double mass;        ///< m^2
        std::int64_t fixed; ///< mass * fixedScale, rounded
    };
    std::vector<Voxel> voxels; ///< grouped by column, in `columns` order
    std::vector<std::pair<std::int64_t, std::size_t>>
        columns;             ///< (column key, first voxel), sorted; one past-the-end entry
    double fixedScale = 1.0; ///< fixed-point units per m^2

    /// Increasing in (leafY, leafZ), as the columns are sorted (multiplied: no shift of negatives).
    static std::int64_t key(int leafY, int leafZ) {
        return std::int64_t(leafY) * (std::int64_t(1) << 32) + (std::int64_t(leafZ) + (std::int64_t(1) << 31));
    }
    /// Voxels of the column with leaf origin (., leafY, leafZ): [first, last) in `voxels`.
    std::pair<std::size_t, std::size_t> range(int leafY, int leafZ) const {
        auto it =
            std::lower_bound(columns.begin(), columns.end() - 1, std::make_pair(key(leafY, leafZ), std::size_t(0)),
                             [](const auto& a, const auto& b) { return a.first < b.first; });
        if (it == columns.end() - 1 || it->first != key(leafY, leafZ)) return {0, 0};
        return {it->second, (it + 1)->second};
    }
};

SplatColumns splatColumns(const DoubleTree& splat) {
    SplatColumns out;
    std::vector<const DoubleTree::LeafNodeType*> leaves;
    for (auto it = splat.cbeginLeaf(); it; ++it) leaves.push_back(&*it);
    std::sort(leaves.begin(), leaves.end(), [](const auto* a, const auto* b) {
        const Coord &p = a->origin(), &q = b->origin();
        return std::make_tuple(p.y(), p.z(), p.x()) < std::make_tuple(q.y(), q.z(), q.x());
    });
    double total = 0.0;
    for (const auto* leaf : leaves) {
        const Coord& o = leaf->origin();
        const std::int64_t key = SplatColumns::key(o.y(), o.z());
        for (auto it = leaf->cbeginValueOn(); it; ++it)
            if (*it != 0.0) {
                // A column starts with its first non-zero voxel: no column is empty.
                if (out.columns.empty() || out.columns.back().first != key)
                    out.columns.emplace_back(key, out.voxels.size());
                out.voxels.push_back({it.getCoord(), *it, 0});
                total += std::abs(*it);
            }
    }
    out.columns.emplace_back(std::numeric_limits<std::int64_t>::max(), out.voxels.size());
    // No partial sum of the integers can exceed the total: 2^61 units for it leaves headroom.
    out.fixedScale = total > 0.0 ? std::ldexp(1.0, 61) / total : 1.0;
    for (auto& v : out.voxels) v.fixed = std::llround(v.mass * out.fixedScale);
    return out;
}

/// Leaf origins (y, z) of the output columns: every column within `reach` voxels of a splat column.
std::vector<std::pair<int, int>> outputColumns(const SplatColumns& splat, int reach) {
    const int steps = (reach + kLeafDim - 1) / kLeafDim;
    std::vector<std::pair<int, int>> out;
    for (std::size_t c = 0; c + 1 < splat.columns.size(); ++c) {
        const Coord& v = splat.voxels[splat.columns[c].second].ijk;
        const int ly = v.y() & ~(kLeafDim - 1), lz = v.z() & ~(kLeafDim - 1);
        for (int sy = -steps; sy <= steps; ++sy)
            for (int sz = -steps; sz <= steps; ++sz) out.emplace_back(ly + sy * kLeafDim, lz + sz * kLeafDim);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

} // namespace

PackedBall packBall(const BallStencil& stencil) {
    PackedBall ball;
    ball.reach = stencil.reach;
    ball.span = 2 * stencil.reach + 1;
    ball.rows.resize(stencil.rows.size());
    for (std::size_t i = 0; i < stencil.rows.size(); ++i) {
        const BallStencil::Row& in = stencil.rows[i];
        if (in.empty()) continue;
        PackedBall::Row& row = ball.rows[i];
        row.interior = in.interior;
        row.first = in.interior + 1;
        const int count = static_cast<int>(in.weight.size()) - row.first;
        row.chunks = (count + PackedBall::kChunk - 1) / PackedBall::kChunk;
        row.offset = ball.weights.size();
        const std::size_t width = std::size_t(row.chunks) * PackedBall::kChunk;
        ball.weights.resize(ball.weights.size() + 2 * width, 0.0);
        for (int k = 0; k < count; ++k) {
            const int dx = row.first + k;
            ball.weights[row.offset + std::size_t(k)] = in.weight[std::size_t(dx)];
            ball.weights[row.offset + width + std::size_t(k)] = dx == 0 ? 0.0 : in.weight[std::size_t(dx)];
        }
    }
    return ball;
}

namespace {

/// Sphere kernel sum for one output column of leaves (leaf origin y, z; all x), written as leaves
/// (values times `scale`, voxels with a positive value only). See areaKernelSum's comment.
template <typename LeafT>
void ballSumColumn(const SplatColumns& splat, const PackedBall& ball, int originY, int originZ, double scale,
                   std::vector<LeafT*>& leavesOut) {
    using ValueT = typename LeafT::ValueType;
    constexpr int kChunk = PackedBall::kChunk;
    const int reach = ball.reach, steps = (reach + kLeafDim - 1) / kLeafDim;
    // The splat voxels within reach, and the x extent of what they touch.
    std::vector<std::pair<std::size_t, std::size_t>> ranges;
    int xMin = std::numeric_limits<int>::max(), xMax = std::numeric_limits<int>::min();
    for (int sy = -steps; sy <= steps; ++sy)
        for (int sz = -steps; sz <= steps; ++sz) {
            auto r = splat.range(originY + sy * kLeafDim, originZ + sz * kLeafDim);
            if (r.first == r.second) continue;
            ranges.push_back(r);
            for (std::size_t i = r.first; i < r.second; ++i) {
                xMin = std::min(xMin, splat.voxels[i].ijk.x());
                xMax = std::max(xMax, splat.voxels[i].ijk.x());
            }
        }
    if (ranges.empty()) return;
    // kChunk - 1 cells of margin for the zero padding of the last chunk.
    const int x0 = (xMin - reach - (kChunk - 1)) & ~(kLeafDim - 1);
    const int blocks = (((xMax + reach + kChunk - 1) & ~(kLeafDim - 1)) - x0) / kLeafDim + 1;
    const int len = blocks * kLeafDim;
    // Per line (y, z) of the column: interior runs as a fixed-point difference array, partly
    // covered cells as plain sums.
    std::vector<std::int64_t> diff(std::size_t(64) * (len + 1), 0);
    std::vector<double> part(std::size_t(64) * len, 0.0);
    bool any = false;
    for (const auto& r : ranges)
        for (std::size_t i = r.first; i < r.second; ++i) {
            const SplatColumns::Voxel& v = splat.voxels[i];
            const int vx = v.ijk.x() - x0, vy = v.ijk.y() - originY, vz = v.ijk.z() - originZ;
            const int y0 = std::max(0, vy - reach), y1 = std::min(kLeafDim - 1, vy + reach);
            const int z0 = std::max(0, vz - reach), z1 = std::min(kLeafDim - 1, vz + reach);
            const double mass = v.mass;
            for (int y = y0; y <= y1; ++y) {
                const PackedBall::Row* rows = ball.rowsAt(y - vy) + (reach - vz); // rows[z]: offset (y - vy, z - vz)
                for (int z = z0; z <= z1; ++z) {
                    const PackedBall::Row& row = rows[z];
                    if (row.empty()) continue;
                    any = true;
                    const std::size_t line = std::size_t(y * kLeafDim + z);
                    if (row.interior >= 0) {
                        std::int64_t* d = &diff[line * (len + 1)];
                        d[vx - row.interior] += v.fixed;
                        d[vx + row.interior + 1] -= v.fixed;
                    }
                    // Weights are loaded before the stores, so the compiler need not assume they alias.
                    const double* w = &ball.weights[row.offset];
                    double* cells = &part[line * len] + vx;
                    for (int c = 0; c < row.chunks; ++c, w += kChunk) {
                        double* right = cells + row.first + c * kChunk;
                        const double w0 = w[0], w1 = w[1], w2 = w[2], w3 = w[3];
                        right[0] += mass * w0, right[1] += mass * w1, right[2] += mass * w2, right[3] += mass * w3;
                    }
                    for (int c = 0; c < row.chunks; ++c, w += kChunk) {
                        double* left = cells - row.first - c * kChunk - (kChunk - 1); // cells -dx .. -dx - 3, reversed
                        const double w0 = w[0], w1 = w[1], w2 = w[2], w3 = w[3];
                        left[3] += mass * w0, left[2] += mass * w1, left[1] += mass * w2, left[0] += mass * w3;
                    }
                }
            }
        }
    if (!any) return;
    const double unit = 1.0 / splat.fixedScale;
    std::vector<double> values(std::size_t(blocks) * 512);
    for (int line = 0; line < 64; ++line) {
        const std::int64_t* d = &diff[std::size_t(line) * (len + 1)];
        const double* p = &part[std::size_t(line) * len];
        std::int64_t run = 0;
        for (int x = 0; x < len; ++x) {
            run += d[x];
            values[std::size_t(x / kLeafDim) * 512 + (x % kLeafDim) * 64 + line] = double(run) * unit + p[x];
        }
    }
    for (int b = 0; b < blocks; ++b) {
        const double* block = &values[std::size_t(b) * 512];
        std::unique_ptr<LeafT> leaf;
        for (int n = 0; n < 512; ++n) {
            if (!(block[n] > 0.0)) continue;
            if (!leaf) leaf = std::make_unique<LeafT>(Coord(x0 + b * kLeafDim, originY, originZ), ValueT(0), false);
            leaf->setValueOn(static_cast<openvdb::Index>(n), static_cast<ValueT>(block[n] * scale));
        }
        if (leaf) leavesOut.push_back(leaf.release());
    }
}

} // namespace

template <typename TreeT>
std::unique_ptr<TreeT> ballSum(const DoubleTree& splatTree, const PackedBall& ball, double scale,
                               NullInterrupter* interrupter) {
    using LeafT = typename TreeT::LeafNodeType;
    const SplatColumns splat = splatColumns(splatTree);
    const std::vector<std::pair<int, int>> columns = outputColumns(splat, ball.reach);
    std::vector<std::vector<LeafT*>> leaves(columns.size());
    std::atomic<bool> stop{false};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, columns.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        if (stopRequested(stop, interrupter)) return;
        for (std::size_t c = r.begin(); c != r.end(); ++c)
            ballSumColumn<LeafT>(splat, ball, columns[c].first, columns[c].second, scale, leaves[c]);
    });
    auto tree = std::make_unique<TreeT>(typename TreeT::ValueType(0));
    for (auto& column : leaves)
        for (LeafT* leaf : column) tree->addLeaf(leaf); // the tree takes ownership
    if (stop) throw Interrupted();
    return tree;
}

namespace {

/// Stencil updates per splat voxel of the direct sum: two run ends per row with a full middle,
/// and every (padded) partly covered cell.
std::size_t directUpdates(const PackedBall& ball) {
    std::size_t updates = 0;
    for (const PackedBall::Row& row : ball.rows)
        updates += (row.interior >= 0 ? 2 : 0) + 2 * std::size_t(row.chunks) * PackedBall::kChunk;
    return updates;
}

} // namespace

double directSumCost(std::size_t splatVoxels, const PackedBall& ball) {
    return 0.7 * double(splatVoxels) * double(directUpdates(ball));
}

template std::unique_ptr<openvdb::FloatTree> ballSum<openvdb::FloatTree>(const DoubleTree&, const PackedBall&, double,
                                                                         NullInterrupter*);
template std::unique_ptr<DoubleTree> ballSum<DoubleTree>(const DoubleTree&, const PackedBall&, double,
                                                         NullInterrupter*);

} // namespace soma::vdb::detail
