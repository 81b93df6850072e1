// Area Projection Transform: sampling, projection, kernel sums, multiscale joint grids and the
// scale estimate. All heavy OpenVDB template use of the APT lives in this translation unit.
#include "vdb/area_projection.h"
#include "geometry/constants.h"

#include <openvdb/tools/Merge.h>
#include <openvdb/tree/LeafManager.h>
#include <openvdb/tree/NodeManager.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <fftw3.h>
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <tuple>
#include <type_traits>

namespace soma::vdb {

using openvdb::Coord;
using openvdb::CoordBBox;
using openvdb::DoubleGrid;
using openvdb::DoubleTree;
using openvdb::Vec3d;
using openvdb::Vec3I;
using openvdb::Vec3s;
using openvdb::util::NullInterrupter;

namespace {

using soma::geometry::kPi;
constexpr int kLeafDim = 8; // DoubleTree / FloatTree leaves are 8^3

/// Throws Interrupted when asked to; `percent` >= 0 only from the calling thread.
void checkInterrupt(NullInterrupter* interrupter, int percent = -1) {
    if (interrupter && interrupter->wasInterrupted(percent)) throw Interrupted();
}

/// Scoped start()/end() pair, so end() is called on every exit path.
struct InterruptScope {
    InterruptScope(NullInterrupter* i, const char* name) : interrupter(i) {
        if (interrupter) interrupter->start(name);
    }
    ~InterruptScope() {
        if (interrupter) interrupter->end();
    }
    NullInterrupter* interrupter;
};

openvdb::math::Transform::Ptr voxelTransform(double voxelSize) {
    if (!(voxelSize > 0.0) || !std::isfinite(voxelSize))
        throw std::invalid_argument("area projection: voxel size must be positive");
    return openvdb::math::Transform::createLinearTransform(voxelSize);
}

/// Leaf origins of `tree`, in a vector (for parallel loops over leaves that do not exist yet).
template <typename TreeT>
std::vector<Coord> leafOrigins(const TreeT& tree) {
    std::vector<Coord> origins;
    origins.reserve(tree.leafCount());
    for (auto it = tree.cbeginLeaf(); it; ++it) origins.push_back(it->origin());
    return origins;
}

/// Sums per-thread trees into one (PLATFORM.md: merge with Steal is the fastest).
template <typename TreeT>
std::unique_ptr<TreeT> mergeTrees(std::vector<std::unique_ptr<TreeT>> trees) {
    trees.erase(std::remove(trees.begin(), trees.end(), nullptr), trees.end());
    if (trees.empty()) return std::make_unique<TreeT>(0);
    std::unique_ptr<TreeT> result = std::move(trees.front());
    if (trees.size() > 1) {
        std::vector<TreeT*> others;
        for (std::size_t i = 1; i < trees.size(); ++i) others.push_back(trees[i].get());
        openvdb::tree::DynamicNodeManager<TreeT> manager(*result);
        openvdb::tools::SumMergeOp<TreeT> op(others, openvdb::Steal());
        manager.foreachTopDown(op);
    }
    return result;
}

// ---------------------------------------------------------------------------------------------
// The sphere kernel stencil.

/// Weights of the cells at offsets (dx, dy, dz) from a ball of radius rho (in voxels): the
/// volume of the unit cell inside the ball. Stored per row (dy, dz) as a fully covered middle
/// |dx| <= interior (weight 1) and the partly covered ends w[|dx|] for |dx| > interior.
struct BallStencil {
    struct Row {
        int interior = -1;          ///< cells with |dx| <= interior have weight 1 (-1: none)
        std::vector<double> weight; ///< weight[|dx|] for |dx| in (interior, weight.size())
        bool empty() const { return weight.empty(); }
    };
    int reach = 0; ///< no weight beyond |offset| = reach on any axis
    std::vector<Row> rows;
    const Row& row(int dy, int dz) const { return rows[std::size_t((dy + reach) * (2 * reach + 1) + (dz + reach))]; }
};

/// Length of [lo, hi] inside [-h, h].
double overlap(double lo, double hi, double h) { return std::max(0.0, std::min(hi, h) - std::max(lo, -h)); }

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
    std::vector<Voxel> voxels;                       ///< grouped by column, in `columns` order
    std::vector<std::pair<std::int64_t, std::size_t>> columns; ///< (column key, first voxel), sorted; one past-the-end entry
    double fixedScale = 1.0;                         ///< fixed-point units per m^2

    /// Increasing in (leafY, leafZ), as the columns are sorted (multiplied: no shift of negatives).
    static std::int64_t key(int leafY, int leafZ) { return std::int64_t(leafY) * (std::int64_t(1) << 32) + (std::int64_t(leafZ) + (std::int64_t(1) << 31)); }
    /// Voxels of the column with leaf origin (., leafY, leafZ): [first, last) in `voxels`.
    std::pair<std::size_t, std::size_t> range(int leafY, int leafZ) const {
        auto it = std::lower_bound(columns.begin(), columns.end() - 1, std::make_pair(key(leafY, leafZ), std::size_t(0)),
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
                if (out.columns.empty() || out.columns.back().first != key) out.columns.emplace_back(key, out.voxels.size());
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

/// The stencil's rows packed for the inner loop: each row's partly covered cells as chunks of
/// four weights (zero padded, so the loop has a fixed trip count and no branch per cell), for +dx
/// and for -dx (there the centre cell is zeroed: it is counted once, on the +dx side).
struct PackedBall {
    static constexpr int kChunk = 4; ///< the inner loop below is written out for 4
    struct Row {
        int interior = -1;      ///< cells |dx| <= interior have weight 1 (-1: none)
        int first = 0;          ///< |dx| of the first partly covered cell
        int chunks = 0;         ///< of kChunk weights each, for +dx then for -dx
        std::size_t offset = 0; ///< into `weights`
        bool empty() const { return interior < 0 && chunks == 0; }
    };
    int reach = 0, span = 1;
    std::vector<Row> rows; ///< by (dy + reach) * span + (dz + reach)
    std::vector<double> weights;
    /// The rows at offset dy, indexed by dz + reach.
    const Row* rowsAt(int dy) const { return &rows[std::size_t((dy + reach) * span)]; }
};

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

/// The sphere kernel sum: one task per output column of leaves, no shared writes.
template <typename TreeT>
std::unique_ptr<TreeT> ballSum(const DoubleTree& splatTree, const PackedBall& ball, double scale, NullInterrupter* interrupter) {
    using LeafT = typename TreeT::LeafNodeType;
    const SplatColumns splat = splatColumns(splatTree);
    const std::vector<std::pair<int, int>> columns = outputColumns(splat, ball.reach);
    std::vector<std::vector<LeafT*>> leaves(columns.size());
    std::atomic<bool> stop{false};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, columns.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
        if (stop || (interrupter && interrupter->wasInterrupted())) {
            stop = true;
            return;
        }
        for (std::size_t c = r.begin(); c != r.end(); ++c)
            ballSumColumn<LeafT>(splat, ball, columns[c].first, columns[c].second, scale, leaves[c]);
    });
    auto tree = std::make_unique<TreeT>(typename TreeT::ValueType(0));
    for (auto& column : leaves)
        for (LeafT* leaf : column) tree->addLeaf(leaf); // the tree takes ownership
    if (stop) throw Interrupted();
    return tree;
}

/// Runs `fill(origin, values) -> bool` for every origin in parallel and adds the leaves that
/// got something to a new tree; voxels whose value times `scale` exceeds `threshold` (>= 0) are active.
template <typename TreeT, typename Fill>
std::unique_ptr<TreeT> buildLeaves(const std::vector<Coord>& origins, double scale, double threshold, NullInterrupter* interrupter,
                                   const Fill& fill) {
    using LeafT = typename TreeT::LeafNodeType;
    using ValueT = typename TreeT::ValueType;
    std::vector<LeafT*> leaves(origins.size(), nullptr);
    std::atomic<bool> stop{false};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, origins.size(), 8), [&](const tbb::blocked_range<std::size_t>& r) {
        if (stop || (interrupter && interrupter->wasInterrupted())) {
            stop = true;
            return;
        }
        double values[512];
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            if (!fill(origins[i], values)) continue;
            auto active = [&](int n) { return values[n] > 0.0 && values[n] * scale > threshold; };
            int n = 0;
            while (n < 512 && !active(n)) ++n;
            if (n == 512) continue; // allocate only leaves that get a voxel: many of a Fourier box's get none
            auto* leaf = new LeafT(origins[i], ValueT(0), false);
            for (; n < 512; ++n)
                if (active(n)) leaf->setValueOn(static_cast<openvdb::Index>(n), static_cast<ValueT>(values[n] * scale));
            leaves[i] = leaf;
        }
    });
    auto tree = std::make_unique<TreeT>(ValueT(0));
    for (LeafT* leaf : leaves)
        if (leaf) tree->addLeaf(leaf); // the tree takes ownership
    if (stop) throw Interrupted();
    return tree;
}

// ---------------------------------------------------------------------------------------------
// Kernel sums by FFT, for wide kernels.
//
// The sphere's direct sum pays about 8 pi r^2 updates per splat voxel, the ball's surface, and
// no exact scatter, gather or difference scheme avoids that surface term (docs/apt.md); the
// Gaussian's passes pay 2 reach + 1 taps per voxel of their dense outputs. The same sum is the
// linear convolution of the splat with the kernel, which FFTs give in O(N log N) for the N
// voxels of the box around the splat and the kernel's reach, whatever r. OpenVDB has no FFT;
// FFTW (Debian libfftw3-dev) does it.

/// The smallest even n >= minimum whose prime factors are all 2, 3, 5 or 7: lengths FFTW transforms
/// fast, and even, so that the spectrum of the even kernel is the DCT-I of one octant of it.
int fftLength(int minimum) {
    for (int n = std::max(2, minimum + (minimum & 1));; n += 2) {
        int m = n;
        for (int p : {2, 3, 5, 7})
            while (m % p == 0) m /= p;
        if (m == 1) return n;
    }
}

/// The dense box of a Fourier sum: the splat's bounding box grown by the reach on every side, then
/// by at least one voxel more, so that the circular convolution wraps nothing onto the output.
struct FourierBox {
    Coord origin;             ///< index of the box's first voxel
    std::array<int, 3> n{};   ///< lengths, fftLength each
    CoordBBox output;         ///< where the kernel reaches: the splat's box grown by the reach
    std::size_t voxels() const { return std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]); }
};

FourierBox fourierBox(const CoordBBox& splatBox, int reach) {
    FourierBox box;
    box.origin = splatBox.min() - Coord(reach);
    box.output = CoordBBox(box.origin, splatBox.max() + Coord(reach));
    for (int a = 0; a < 3; ++a) box.n[std::size_t(a)] = fftLength(splatBox.dim()[a] + 2 * reach + 1);
    return box;
}

/// Stencil updates per splat voxel of the direct sum: two run ends per row with a full middle,
/// and every (padded) partly covered cell.
std::size_t directUpdates(const PackedBall& ball) {
    std::size_t updates = 0;
    for (const PackedBall::Row& row : ball.rows) updates += (row.interior >= 0 ? 2 : 0) + 2 * std::size_t(row.chunks) * PackedBall::kChunk;
    return updates;
}

/// Cost models in nanoseconds of one core, fitted to the body study (docs/apt.md: 5 mm voxels,
/// radii 2-30 cm, where the routes cost the same at r = 6-8 voxels): the direct sum per stencil
/// update; the Fourier sum per box voxel, its three transforms growing with log2 N, plus the
/// passes that zero, fill, multiply and read the box, in double precision; single precision (a
/// FloatGrid's sum) at 0.6 of that, the ratio of the two routes' times on the body study at
/// r = 6-10 voxels (apt.* 4).
double directSumCost(std::size_t splatVoxels, const PackedBall& ball) { return 0.7 * double(splatVoxels) * double(directUpdates(ball)); }
double fourierSumCost(const FourierBox& box, bool single) {
    const double n = double(box.voxels());
    return (single ? 0.6 : 1.0) * n * (std::log2(n) + 20.0);
}
/// The Gaussian's passes per tap (one multiply-add of a gathered input), ns, set so that the
/// choice follows the routes' measured ratio on the unit sphere at s / 4 and on the body at
/// R = 10 cm, 5 mm (docs/apt.md).
constexpr double kPassNsPerTap = 1.0;
/// Boxes above this many voxels go to the direct sum, to bound memory: a box is held in doubles
/// (singles for a FloatGrid), its spectrum in an eighth of that, 1.2 GB together at the limit.
constexpr std::size_t kMaxFourierVoxels = std::size_t(1) << 27;

/// FFTW keeps its planner in global state (one per precision, each its own library): plans are
/// made and destroyed under one lock. Their parallel loops run on TBB (fftw_threads_set_callback)
/// split into a fixed number of jobs, so a plan, and its rounding, do not depend on the machine's
/// thread count. Four, not more: FFTW_ESTIMATE's plans for 8 jobs were up to 3 x slower on some
/// box lengths of the body study (288 x 150 x 420: 0.13 s against 0.04 s a transform, on 2 cores);
/// over its 21 Fourier radii the transforms took 2.6 s with 8 jobs, 2.3 s with 4 or 2.
constexpr int kFftJobs = 4;
void tbbParallelLoop(void* (*work)(char*), char* jobs, std::size_t jobSize, int count, void*) {
    tbb::parallel_for(0, count, [&](int i) { work(jobs + jobSize * std::size_t(i)); });
}
std::mutex& fftwPlanner() {
    static std::mutex mutex;
    static std::once_flag once;
    std::call_once(once, [] {
        fftw_init_threads();
        fftw_threads_set_callback(&tbbParallelLoop, nullptr);
        fftwf_init_threads();
        fftwf_threads_set_callback(&tbbParallelLoop, nullptr);
    });
    return mutex;
}

/// FFTW's API in the precision of `Real`: the transforms of a sum run in the precision of the
/// grid it fills (a FloatGrid's in single, twice the values per vector register and half the
/// memory traffic of double).
template <typename Real>
struct Fftw;
template <>
struct Fftw<double> {
    using Plan = fftw_plan;
    using Complex = fftw_complex;
    static constexpr auto planR2c = fftw_plan_dft_r2c_3d;
    static constexpr auto planC2r = fftw_plan_dft_c2r_3d;
    static constexpr auto execute = fftw_execute;
    static constexpr auto destroy = fftw_destroy_plan;
    static constexpr auto withThreads = fftw_plan_with_nthreads;
    /// Values below this fraction of a sum's largest are rounding, not kernel: left inactive.
    static constexpr double kRounding = 1e-12;
};
template <>
struct Fftw<float> {
    using Plan = fftwf_plan;
    using Complex = fftwf_complex;
    static constexpr auto planR2c = fftwf_plan_dft_r2c_3d;
    static constexpr auto planC2r = fftwf_plan_dft_c2r_3d;
    static constexpr auto execute = fftwf_execute;
    static constexpr auto destroy = fftwf_destroy_plan;
    static constexpr auto withThreads = fftwf_plan_with_nthreads;
    /// Single precision's rounding reached 2.3e-7 of the largest value on the body study (radii
    /// 10-30 cm at 5 mm, against the double route), so values under 1e-6 of the largest are left
    /// inactive: they could be rounding.
    static constexpr double kRounding = 1e-6;
};

struct FftwFree {
    void operator()(void* p) const { fftw_free(p); }
};
using FftwBuffer = std::unique_ptr<void, FftwFree>;

/// An aligned buffer of `bytes` for FFTW (fftw_malloc's alignment serves both precisions). Large
/// ones are backed by transparent huge pages where the kernel offers them on request (Linux,
/// "madvise" mode): faulting in a few hundred MB of 4 kB pages costs about as much as the
/// transforms that follow.
FftwBuffer fftwBuffer(std::size_t bytes) {
    FftwBuffer buffer(fftw_malloc(bytes));
    if (!buffer) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    constexpr std::uintptr_t kHuge = std::uintptr_t(1) << 21;
    const auto start = reinterpret_cast<std::uintptr_t>(buffer.get());
    const std::uintptr_t begin = (start + kHuge - 1) & ~(kHuge - 1), end = (start + bytes) & ~(kHuge - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE); // advice only: failure is harmless
#endif
    return buffer;
}

/// The Fourier route's two buffers, kept across the radii of a multiscale transform: faulting in
/// fresh pages costs more than the transforms (zeroing a new 230 MB buffer: 0.28 s, against
/// 0.13 s for the forward FFT into it). Grown by a quarter more than asked, so that the growing
/// boxes of ascending radii reallocate rarely.
class FourierWorkspace {
public:
    template <typename Real>
    Real* data(std::size_t count) { return static_cast<Real*>(reserve(data_, dataBytes_, count * sizeof(Real))); }
    double* spectrum(std::size_t count) { return static_cast<double*>(reserve(spectrum_, spectrumBytes_, count * sizeof(double))); }

private:
    static void* reserve(FftwBuffer& buffer, std::size_t& have, std::size_t bytes) {
        if (bytes > have) {
            buffer.reset();
            have = bytes + bytes / 4;
            buffer = fftwBuffer(have);
        }
        return buffer.get();
    }
    FftwBuffer data_, spectrum_;
    std::size_t dataBytes_ = 0, spectrumBytes_ = 0;
};

/// A plan of the precision of `Real`, destroyed under the planner's lock.
template <typename Real = double>
class FftwPlan {
public:
    template <typename MakePlan>
    explicit FftwPlan(MakePlan make, int jobs = kFftJobs) {
        std::lock_guard<std::mutex> lock(fftwPlanner());
        Fftw<Real>::withThreads(jobs);
        plan_ = make();
        if (!plan_) throw std::runtime_error("area projection: FFTW could not plan a transform");
    }
    ~FftwPlan() {
        std::lock_guard<std::mutex> lock(fftwPlanner());
        Fftw<Real>::destroy(plan_);
    }
    FftwPlan(const FftwPlan&) = delete;
    FftwPlan& operator=(const FftwPlan&) = delete;
    void execute() const { Fftw<Real>::execute(plan_); }
    /// On another array laid out as the planned one (new-array execute; the plan is FFTW_UNALIGNED).
    void execute(double* inOut) const { fftw_execute_r2r(plan_, inOut, inOut); }

private:
    typename Fftw<Real>::Plan plan_ = nullptr;
};

/// The spectrum of the stencil placed at the origin of the box (wrapped): the stencil is even in
/// each axis, so its DFT is real and even, and equals the 3D DCT-I of its octant |offset| <=
/// n / 2. Returned on that octant, (n0/2 + 1) x (n1/2 + 1) x (n2/2 + 1), z fastest.
const double* stencilSpectrum(const BallStencil& stencil, const FourierBox& box, FourierWorkspace& workspace) {
    const int h0 = box.n[0] / 2 + 1, h1 = box.n[1] / 2 + 1, h2 = box.n[2] / 2 + 1, reach = stencil.reach;
    const std::size_t strideY = std::size_t(h2), strideX = std::size_t(h1) * std::size_t(h2);
    double* k = workspace.spectrum(std::size_t(h0) * strideX);
    // The 3D DCT-I as three passes of 1D ones: the stencil fills only the corner [0, reach]^3 of
    // the octant (the box is at least 2 reach + 1 long on every axis), so the passes along z and
    // y run on the slabs x <= reach only, where FFTW's 3D plan would transform every row three
    // times. Each pass is one serial plan executed on its slabs in parallel: FFTW 3.3.10's own
    // threaded DCT-I plans are 10-100 times slower than serial ones for some lengths.
    auto plan = [&](int length, int rows, std::size_t stride, std::size_t distance) {
        const int n[1] = {length};
        const fftw_r2r_kind kind[1] = {FFTW_REDFT00};
        return FftwPlan<>([&] {
            return fftw_plan_many_r2r(1, n, rows, k, nullptr, int(stride), int(distance), k, nullptr, int(stride), int(distance), kind,
                                      FFTW_ESTIMATE | FFTW_UNALIGNED);
        }, 1);
    };
    const FftwPlan<> alongZ = plan(h2, reach + 1, 1, strideY);       // slab x: rows y <= reach
    const FftwPlan<> alongY = plan(h1, h2, strideY, 1);              // slab x: every z
    const FftwPlan<> alongX = plan(h0, h2, strideX, 1);              // slab y: every z
    tbb::parallel_for(0, h0, [&](int x) { std::fill(k + std::size_t(x) * strideX, k + std::size_t(x + 1) * strideX, 0.0); });
    for (int dy = 0; dy <= reach; ++dy)
        for (int dz = 0; dz <= reach; ++dz) {
            const BallStencil::Row& row = stencil.row(dy, dz);
            for (std::size_t dx = 0; dx < row.weight.size(); ++dx) k[dx * strideX + std::size_t(dy) * strideY + std::size_t(dz)] = row.weight[dx];
        }
    tbb::parallel_for(0, reach + 1, [&](int x) {
        double* slab = k + std::size_t(x) * strideX;
        alongZ.execute(slab);
        alongY.execute(slab);
    });
    tbb::parallel_for(0, h1, [&](int y) { alongX.execute(k + std::size_t(y) * strideY); });
    return k;
}

/// A kernel sum as a convolution by FFT over `box`, for a kernel even in every axis, whose
/// spectrum is real: `spectrumRow(mi, mj, buffer)` returns its n2 / 2 + 1 values at frequencies
/// (mi, mj, 0..n2/2), mi <= n0 / 2, mj <= n1 / 2 (`buffer` has room for them). Transforms in the
/// precision of the output tree's values; values times `scale`; voxels above Fftw::kRounding of
/// the largest value and above `pruneBelow` (output units) are active.
template <typename TreeT, typename SpectrumRow>
std::unique_ptr<TreeT> sumFourier(const DoubleTree& splat, const FourierBox& box, const SpectrumRow& spectrumRow, double scale,
                                  double pruneBelow, FourierWorkspace& workspace, NullInterrupter* interrupter) {
    using LeafT = typename TreeT::LeafNodeType;
    using Real = typename TreeT::ValueType;
    using Complex = typename Fftw<Real>::Complex;
    const int n0 = box.n[0], n1 = box.n[1], n2 = box.n[2];
    const std::size_t row = 2 * (std::size_t(n2) / 2 + 1); // real row length of FFTW's in-place layout
    const std::size_t h2 = std::size_t(n2) / 2 + 1;
    auto at = [&](int i, int j, int k) { return (std::size_t(i) * std::size_t(n1) + std::size_t(j)) * row + std::size_t(k); };

    Real* data = workspace.data<Real>(std::size_t(n0) * std::size_t(n1) * row);
    auto* complex = reinterpret_cast<Complex*>(data);
    FftwPlan<Real> forward([&] { return Fftw<Real>::planR2c(n0, n1, n2, data, complex, FFTW_ESTIMATE); });
    FftwPlan<Real> inverse([&] { return Fftw<Real>::planC2r(n0, n1, n2, complex, data, FFTW_ESTIMATE); });
    tbb::parallel_for(0, n0, [&](int i) { std::fill(data + at(i, 0, 0), data + at(i + 1, 0, 0), Real(0)); });
    for (auto it = splat.cbeginValueOn(); it; ++it) {
        const Coord p = it.getCoord() - box.origin;
        data[at(p.x(), p.y(), p.z())] = static_cast<Real>(*it);
    }
    forward.execute();
    checkInterrupt(interrupter);
    // Multiply by the stencil's real spectrum, with the inverse transform's 1 / N.
    const double norm = 1.0 / double(box.voxels());
    tbb::parallel_for(0, n0, [&](int i) {
        const std::size_t mi = std::size_t(std::min(i, n0 - i));
        std::vector<double> buffer(h2);
        for (int j = 0; j < n1; ++j) {
            const double* k = spectrumRow(mi, std::size_t(std::min(j, n1 - j)), buffer.data());
            Complex* c = complex + (std::size_t(i) * std::size_t(n1) + std::size_t(j)) * h2;
            for (std::size_t m = 0; m < h2; ++m) {
                const Real f = static_cast<Real>(k[m] * norm);
                c[m][0] *= f;
                c[m][1] *= f;
            }
        }
    });
    inverse.execute();
    checkInterrupt(interrupter);

    const double largest = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, n0), 0.0,
        [&](const tbb::blocked_range<int>& r, double m) {
            for (int i = r.begin(); i != r.end(); ++i)
                for (int j = 0; j < n1; ++j) {
                    const Real* line = data + at(i, j, 0);
                    m = std::max(m, double(*std::max_element(line, line + n2)));
                }
            return m;
        },
        [](double a, double b) { return std::max(a, b); });
    // Leaves of the output region (the box's padding holds no kernel), aligned to the leaf grid.
    const CoordBBox& region = box.output;
    std::vector<Coord> origins;
    const Coord lo = region.min() & ~(kLeafDim - 1);
    for (int x = lo.x(); x <= region.max().x(); x += kLeafDim)
        for (int y = lo.y(); y <= region.max().y(); y += kLeafDim)
            for (int z = lo.z(); z <= region.max().z(); z += kLeafDim) origins.emplace_back(x, y, z);
    const double threshold = std::max(Fftw<Real>::kRounding * largest * scale, pruneBelow);
    return buildLeaves<TreeT>(origins, scale, threshold, interrupter, [&](const Coord& origin, double (&out)[512]) {
        const Coord a = Coord::maxComponent(origin, region.min());
        const Coord b = Coord::minComponent(origin + Coord(kLeafDim - 1), region.max());
        std::fill(out, out + 512, 0.0);
        for (int x = a.x(); x <= b.x(); ++x)
            for (int y = a.y(); y <= b.y(); ++y) {
                const Real* line = data + at(x - box.origin.x(), y - box.origin.y(), 0);
                for (int z = a.z(); z <= b.z(); ++z) out[LeafT::coordToOffset(Coord(x, y, z))] = line[z - box.origin.z()];
            }
        return true;
    });
}

/// The sphere kernel's sum by FFT: the stencil's spectrum on its octant.
template <typename TreeT>
std::unique_ptr<TreeT> ballSumFourier(const DoubleTree& splat, const BallStencil& stencil, const FourierBox& box, double scale,
                                      FourierWorkspace& workspace, NullInterrupter* interrupter) {
    const double* spectrum = stencilSpectrum(stencil, box, workspace);
    checkInterrupt(interrupter);
    const std::size_t h1 = std::size_t(box.n[1]) / 2 + 1, h2 = std::size_t(box.n[2]) / 2 + 1;
    auto spectrumRow = [&](std::size_t mi, std::size_t mj, double*) { return spectrum + (mi * h1 + mj) * h2; };
    return sumFourier<TreeT>(splat, box, spectrumRow, scale, 0.0, workspace, interrupter);
}

/// The DFT of the even 1D kernel `w` (w[0] at 0, w[k] at +-k) wrapped onto length n, at
/// frequencies 0..n/2: real, w[0] + 2 sum_k w[k] cos(2 pi k m / n).
std::vector<double> evenKernelSpectrum(const std::vector<double>& w, int n) {
    std::vector<double> spectrum(std::size_t(n / 2 + 1));
    for (std::size_t m = 0; m < spectrum.size(); ++m) {
        double sum = w[0];
        for (std::size_t k = 1; k < w.size(); ++k) sum += 2.0 * w[k] * std::cos(2.0 * kPi * double(k * m % std::size_t(n)) / n);
        spectrum[m] = sum;
    }
    return spectrum;
}

/// The separable kernel w x w x w by FFT: its spectrum is the product of the three 1D ones.
template <typename TreeT>
std::unique_ptr<TreeT> separableSumFourier(const DoubleTree& splat, const std::vector<double>& w, const FourierBox& box, double scale,
                                           double pruneBelow, FourierWorkspace& workspace, NullInterrupter* interrupter) {
    const std::vector<double> sx = evenKernelSpectrum(w, box.n[0]), sy = evenKernelSpectrum(w, box.n[1]), sz = evenKernelSpectrum(w, box.n[2]);
    auto spectrumRow = [&](std::size_t mi, std::size_t mj, double* buffer) {
        const double f = sx[mi] * sy[mj];
        for (std::size_t m = 0; m < sz.size(); ++m) buffer[m] = f * sz[m];
        return static_cast<const double*>(buffer);
    };
    return sumFourier<TreeT>(splat, box, spectrumRow, scale, pruneBelow, workspace, interrupter);
}

// ---------------------------------------------------------------------------------------------
// The Gaussian kernel: three sparse 1D passes.

/// One pass of a symmetric 1D kernel `w` (w[0] at offset 0, w[k] at +-k) along `axis`.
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
    auto fill = [&](const Coord& origin, double (&out)[512]) {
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

template <typename GridT>
void describe(GridT& grid, double radius, const AreaProjectionSettings& settings) {
    grid.insertMeta("soma_radius", openvdb::DoubleMetadata(radius));
    grid.insertMeta("soma_kernel", openvdb::StringMetadata(settings.kernel == ProjectionKernel::Sphere ? "sphere" : "gaussian"));
    grid.insertMeta("soma_kernel_scale", openvdb::DoubleMetadata(settings.kernelScale));
    const char* side = settings.side == ProjectionSide::Inward ? "inward" : settings.side == ProjectionSide::Outward ? "outward" : "both";
    grid.insertMeta("soma_side", openvdb::StringMetadata(side));
    grid.insertMeta("soma_quantity", openvdb::StringMetadata(settings.normalize ? "MAPT (area / 4 pi R^2)" : "APT (m^2)"));
}

/// settings.gaussianTolerance (MAPT units) in the output's units at `radius`.
double gaussianPruneBelow(const AreaProjectionSettings& s, double radius) {
    return s.normalize ? s.gaussianTolerance : s.gaussianTolerance * 4.0 * kPi * radius * radius;
}

void checkSettings(const AreaProjectionSettings& s) {
    if (!(s.gaussianTolerance >= 0.0)) throw std::invalid_argument("area projection: the Gaussian tolerance must be >= 0");
    if (!(s.voxelSize > 0.0)) throw std::invalid_argument("area projection: voxel size must be positive");
    if (!(s.kernelScale > 0.0 && s.kernelScale < 1.0)) throw std::invalid_argument("area projection: kernel scale c must be in (0, 1)");
}

/// Simpson's rule on [a, b].
template <typename F>
double integrate(const F& f, double a, double b, int n = 2000) {
    double h = (b - a) / n, sum = f(a) + f(b);
    for (int i = 1; i < n; ++i) sum += f(a + i * h) * (i % 2 ? 4 : 2);
    return sum * h / 3;
}

/// k for a k x k subdivision whose pieces have edges no longer than `spacing`.
std::size_t subdivisions(double longestEdge, double spacing) {
    return std::max<std::size_t>(1, std::size_t(std::ceil(longestEdge / spacing)));
}

/// Samples for one triangle: k^2 congruent pieces, unless the triangle is a sliver whose k^2
/// would exceed 4 times its area in spacing^2 (then that many quasi-random samples instead).
std::size_t sampleCount(double area, double longestEdge, double spacing) {
    if (!(area > 0.0)) return 0;
    std::size_t k = subdivisions(longestEdge, spacing);
    std::size_t byArea = std::max<std::size_t>(1, std::size_t(std::ceil(area / (spacing * spacing))));
    return k * k <= 4 * byArea ? k * k : byArea;
}

} // namespace

// ---------------------------------------------------------------------------------------------

double SurfaceSamples::totalArea() const {
    double sum = 0.0;
    for (float a : areas) sum += a;
    return sum;
}

SurfaceSamples sampleTriangleMesh(const std::vector<Vec3s>& points, const std::vector<Vec3I>& triangles, double spacing,
                                  const std::vector<Vec3s>* vertexNormals) {
    if (!(spacing > 0.0)) throw std::invalid_argument("sampleTriangleMesh: spacing must be positive");
    if (vertexNormals && vertexNormals->size() != points.size())
        throw std::invalid_argument("sampleTriangleMesh: one vertex normal per point expected");
    // Counts first, so the samples can be written in parallel without locks.
    std::vector<std::size_t> first(triangles.size() + 1, 0);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const Vec3I& f = triangles[t];
        for (int i = 0; i < 3; ++i)
            if (f[i] >= points.size()) throw std::invalid_argument("sampleTriangleMesh: triangle index out of range");
        const Vec3d a(points[f[0]]), b(points[f[1]]), c(points[f[2]]);
        double area = 0.5 * (b - a).cross(c - a).length();
        double edge = std::max({(b - a).length(), (c - b).length(), (a - c).length()});
        first[t + 1] = first[t] + sampleCount(area, edge, spacing);
    }
    SurfaceSamples samples;
    samples.positions.resize(first.back());
    samples.normals.resize(first.back());
    samples.areas.resize(first.back());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles.size(), 1024), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t t = r.begin(); t != r.end(); ++t) {
            std::size_t count = first[t + 1] - first[t];
            if (count == 0) continue;
            const Vec3I& f = triangles[t];
            const Vec3d a(points[f[0]]), b(points[f[1]]), c(points[f[2]]);
            Vec3d cross = (b - a).cross(c - a);
            const double area = 0.5 * cross.length();
            const Vec3d faceNormal = cross / cross.length();
            const float piece = static_cast<float>(area / count);
            std::size_t out = first[t];
            auto emit = [&](double u, double v) { // barycentric (1 - u - v, u, v)
                Vec3d p = a + u * (b - a) + v * (c - a);
                Vec3d n = faceNormal;
                if (vertexNormals) {
                    n = (1 - u - v) * Vec3d((*vertexNormals)[f[0]]) + u * Vec3d((*vertexNormals)[f[1]]) +
                        v * Vec3d((*vertexNormals)[f[2]]);
                    double len = n.length();
                    n = len > 0 ? n / len : faceNormal;
                }
                samples.positions[out] = Vec3s(p);
                samples.normals[out] = Vec3s(n);
                samples.areas[out] = piece;
                ++out;
            };
            const double edge = std::max({(b - a).length(), (c - b).length(), (a - c).length()});
            const std::size_t k = subdivisions(edge, spacing);
            if (k * k == count) {
                for (std::size_t i = 0; i < k; ++i)
                    for (std::size_t j = 0; i + j < k; ++j) {
                        emit((i + 1.0 / 3) / k, (j + 1.0 / 3) / k);                 // "upward" sub-triangle
                        if (i + j + 1 < k) emit((i + 2.0 / 3) / k, (j + 2.0 / 3) / k); // "downward" one
                    }
            } else {
                // A sliver: the R2 low-discrepancy sequence folded into the triangle (measure-preserving).
                constexpr double a1 = 0.7548776662466927, a2 = 0.5698402909980532;
                for (std::size_t i = 0; i < count; ++i) {
                    double u = std::fmod(0.5 + a1 * double(i + 1), 1.0), v = std::fmod(0.5 + a2 * double(i + 1), 1.0);
                    if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
                    emit(u, v);
                }
            }
        }
    });
    return samples;
}

SurfaceSamples sampleTriangleMesh(const io::Mesh& mesh, double spacing) {
    std::vector<Vec3s> points;
    points.reserve(mesh.vertexCount());
    for (const io::Vec3f& p : mesh.positions) points.emplace_back(p[0], p[1], p[2]);
    std::vector<Vec3I> triangles;
    triangles.reserve(mesh.triangleCount());
    for (const io::Triangle& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    return sampleTriangleMesh(points, triangles, spacing);
}

SurfaceSamples samplePointCloud(const std::vector<Vec3s>& points, const std::vector<Vec3s>& normals, double areaPerPoint) {
    if (normals.size() != points.size()) throw std::invalid_argument("samplePointCloud: one normal per point expected");
    if (!(areaPerPoint > 0.0)) throw std::invalid_argument("samplePointCloud: area per point must be positive");
    SurfaceSamples samples;
    samples.positions.reserve(points.size());
    samples.normals.reserve(points.size());
    samples.areas.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        double len = normals[i].length();
        if (!(len > 0.0) || !std::isfinite(len)) continue;
        samples.positions.push_back(points[i]);
        samples.normals.push_back(normals[i] / static_cast<float>(len));
        samples.areas.push_back(static_cast<float>(areaPerPoint));
    }
    return samples;
}

double estimateAreaPerPoint(const std::vector<Vec3s>& points, int k) {
    if (k < 2) throw std::invalid_argument("estimateAreaPerPoint: k must be at least 2");
    if (points.size() <= std::size_t(k)) throw std::invalid_argument("estimateAreaPerPoint: too few points");
    const std::size_t probes = std::min<std::size_t>(2000, points.size());
    const std::size_t stride = points.size() / probes;
    std::vector<double> densities(probes);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, probes, 16), [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<float> d2(points.size());
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const Vec3s& p = points[i * stride];
            for (std::size_t j = 0; j < points.size(); ++j) d2[j] = (points[j] - p).lengthSqr();
            // d2 holds the point itself (0): the k-th neighbour is at index k.
            std::nth_element(d2.begin(), d2.begin() + k, d2.end());
            densities[i] = (k - 1) / (kPi * std::max(1e-30, double(d2[std::size_t(k)])));
        }
    });
    std::nth_element(densities.begin(), densities.begin() + densities.size() / 2, densities.end());
    return 1.0 / densities[densities.size() / 2];
}

double referenceLength(double area) {
    if (!(area > 0.0)) throw std::invalid_argument("referenceLength: area must be positive");
    return std::sqrt(area / (80.0 * kPi));
}

std::vector<double> thesisRadii(double s, int count) {
    std::vector<double> radii;
    for (int i = 1; i <= count; ++i) radii.push_back(s * i);
    return radii;
}

std::string scaleGridName(const std::string& prefix, double radius, int decimals) {
    char text[64];
    std::snprintf(text, sizeof text, "%s_r%.*f", prefix.c_str(), decimals, radius);
    return text;
}

DoubleGrid::Ptr projectArea(const SurfaceSamples& samples, double radius, double voxelSize, ProjectionSide side,
                            NullInterrupter* interrupter) {
    openvdb::math::Transform::Ptr xform = voxelTransform(voxelSize);
    if (!(radius > 0.0)) throw std::invalid_argument("projectArea: radius must be positive");
    const double inv = 1.0 / voxelSize;
    using Trees = tbb::enumerable_thread_specific<std::unique_ptr<DoubleTree>>;
    Trees perThread([] { return std::make_unique<DoubleTree>(0.0); });
    std::atomic<bool> stop{false};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, samples.size(), 8192), [&](const tbb::blocked_range<std::size_t>& r) {
        if (stop || (interrupter && interrupter->wasInterrupted())) {
            stop = true;
            return;
        }
        openvdb::tree::ValueAccessor<DoubleTree> acc(*perThread.local());
        auto add = [&](const Vec3d& q, double area) {
            acc.modifyValue(Coord::round(q * inv), [area](double& v) { v += area; });
        };
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const Vec3d p(samples.positions[i]), n(samples.normals[i]);
            const double area = samples.areas[i];
            if (side != ProjectionSide::Outward) add(p - radius * n, area);
            if (side != ProjectionSide::Inward) add(p + radius * n, area);
        }
    });
    if (stop) throw Interrupted();
    std::vector<std::unique_ptr<DoubleTree>> trees;
    for (auto& tree : perThread) trees.push_back(std::move(tree));
    DoubleGrid::Ptr grid = DoubleGrid::create(openvdb::SharedPtr<DoubleTree>(mergeTrees(std::move(trees)).release()));
    grid->setTransform(xform);
    grid->setName("projected_area");
    return grid;
}

namespace {

/// The Fourier box for a kernel of `reach` voxels when `method` (Automatic: the cost model against
/// `directCost()`, ns) takes the Fourier route; none for the direct one. Fourier asked for on a box
/// over kMaxFourierVoxels is an error; Automatic then goes direct.
template <typename DirectCost>
std::optional<FourierBox> chooseFourier(const DoubleGrid& splat, int reach, KernelSumMethod method, bool single,
                                        const DirectCost& directCost) {
    if (method == KernelSumMethod::Direct || splat.tree().empty()) return std::nullopt;
    CoordBBox bbox;
    splat.tree().evalActiveVoxelBoundingBox(bbox);
    const FourierBox box = fourierBox(bbox, reach);
    if (box.voxels() > kMaxFourierVoxels) {
        if (method == KernelSumMethod::Fourier)
            throw std::invalid_argument("areaKernelSum: the box of a Fourier sum would hold " + std::to_string(box.voxels()) +
                                        " voxels, more than the " + std::to_string(kMaxFourierVoxels) + " allowed");
        return std::nullopt;
    }
    if (method == KernelSumMethod::Automatic && !(fourierSumCost(box, single) < directCost())) return std::nullopt;
    return box;
}

/// The Gaussian's three passes, then the output leaves (values times `scale`, those above
/// `pruneBelow` active).
template <typename TreeT>
std::unique_ptr<TreeT> gaussianPasses(const DoubleTree& splat, const std::vector<double>& w, double scale, double pruneBelow,
                                      NullInterrupter* interrupter) {
    std::unique_ptr<DoubleTree> pass = convolveAxis(splat, 0, w, interrupter);
    pass = convolveAxis(*pass, 1, w, interrupter);
    pass = convolveAxis(*pass, 2, w, interrupter);
    const DoubleTree& last = *pass;
    return buildLeaves<TreeT>(leafOrigins(last), scale, pruneBelow, interrupter, [&](const Coord& origin, double (&out)[512]) {
        const auto* leaf = last.probeConstLeaf(origin);
        for (int n = 0; n < 512; ++n) out[n] = leaf->isValueOn(openvdb::Index(n)) ? leaf->getValue(openvdb::Index(n)) : 0.0;
        return true;
    });
}

/// Cost (ns) of the Gaussian's passes: each voxel of a pass's output leaves gathers 2 reach + 1
/// inputs; the outputs are the leaves convolveAxis would write along x, then y, then z.
double passesSumCost(const DoubleTree& splat, int reach) {
    std::vector<Coord> leaves = leafOrigins(splat);
    double outputLeaves = 0;
    for (int axis = 0; axis < 3; ++axis) {
        leaves = passOrigins(leaves, axis, reach);
        outputLeaves += double(leaves.size());
    }
    return kPassNsPerTap * 512.0 * outputLeaves * (2.0 * reach + 1.0);
}

/// areaKernelSum, with the Fourier route's buffers from `workspace`.
template <typename GridT>
typename GridT::Ptr kernelSum(const DoubleGrid& splat, ProjectionKernel kernel, double sigma, double scale, NullInterrupter* interrupter,
                              double pruneBelow, KernelSumMethod method, FourierWorkspace& workspace) {
    using TreeT = typename GridT::TreeType;
    const double voxel = splat.voxelSize()[0];
    if (!(sigma > 0.0)) throw std::invalid_argument("areaKernelSum: sigma must be positive");
    if (!(pruneBelow >= 0.0)) throw std::invalid_argument("areaKernelSum: the pruning tolerance must be >= 0");
    const double rho = sigma / voxel; // kernel radius in voxels
    constexpr bool single = std::is_same_v<typename TreeT::ValueType, float>; // the Fourier route's precision
    std::unique_ptr<TreeT> tree;
    if (kernel == ProjectionKernel::Sphere) {
        const BallStencil stencil = makeBallStencil(rho);
        const PackedBall ball = packBall(stencil);
        if (const auto box = chooseFourier(splat, stencil.reach, method, single,
                                           [&] { return directSumCost(splat.tree().activeVoxelCount(), ball); }))
            tree = ballSumFourier<TreeT>(splat.tree(), stencil, *box, scale, workspace, interrupter);
        else
            tree = ballSum<TreeT>(splat.tree(), ball, scale, interrupter);
    } else {
        // g = sqrt(2/pi) sigma: a line through the kernel centre then collects 2 sigma, as the ball's chord.
        const double g = std::sqrt(2.0 / kPi) * rho;
        const int reach = std::max(1, static_cast<int>(std::ceil(4.0 * g)));
        std::vector<double> w(std::size_t(reach) + 1);
        for (int k = 0; k <= reach; ++k) w[std::size_t(k)] = std::exp(-0.5 * k * k / (g * g));
        if (const auto box = chooseFourier(splat, reach, method, single, [&] { return passesSumCost(splat.tree(), reach); }))
            tree = separableSumFourier<TreeT>(splat.tree(), w, *box, scale, pruneBelow, workspace, interrupter);
        else
            tree = gaussianPasses<TreeT>(splat.tree(), w, scale, pruneBelow, interrupter);
    }
    typename GridT::Ptr grid = GridT::create(openvdb::SharedPtr<TreeT>(tree.release()));
    grid->setTransform(splat.transform().copy());
    return grid;
}

} // namespace

template <typename GridT>
typename GridT::Ptr areaKernelSum(const DoubleGrid& splat, ProjectionKernel kernel, double sigma, double scale,
                                  NullInterrupter* interrupter, double pruneBelow, KernelSumMethod method) {
    FourierWorkspace workspace;
    return kernelSum<GridT>(splat, kernel, sigma, scale, interrupter, pruneBelow, method, workspace);
}

template <typename GridT>
typename GridT::Ptr areaProjection(const SurfaceSamples& samples, double radius, const AreaProjectionSettings& settings,
                                   NullInterrupter* interrupter) {
    checkSettings(settings);
    InterruptScope scope(interrupter, "area projection transform");
    checkInterrupt(interrupter, 0);
    DoubleGrid::Ptr splat = projectArea(samples, radius, settings.voxelSize, settings.side, interrupter);
    checkInterrupt(interrupter, 30);
    const double scale = settings.normalize ? 1.0 / (4.0 * kPi * radius * radius) : 1.0;
    typename GridT::Ptr grid = areaKernelSum<GridT>(*splat, settings.kernel, settings.kernelScale * radius, scale, interrupter,
                                                        gaussianPruneBelow(settings, radius), settings.sumMethod);
    grid->setName(scaleGridName(settings.normalize ? "mapt" : "apt", radius));
    describe(*grid, radius, settings);
    checkInterrupt(interrupter, 100);
    return grid;
}

template <typename GridT>
MultiscaleAreaProjection<GridT> multiscaleAreaProjection(const SurfaceSamples& samples, std::vector<double> radii,
                                                         const AreaProjectionSettings& settings, bool keepScales,
                                                         NullInterrupter* interrupter) {
    using TreeT = typename GridT::TreeType;
    using LeafT = typename TreeT::LeafNodeType;
    using ValueT = typename GridT::ValueType;
    checkSettings(settings);
    std::sort(radii.begin(), radii.end());
    radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
    if (radii.empty() || !(radii.front() > 0.0)) throw std::invalid_argument("multiscale area projection: radii must be positive");
    // The fewest decimals (at least 3, i.e. millimetres) that keep every scale grid's name unique.
    int decimals = 3;
    for (; decimals < 9; ++decimals) {
        std::set<std::string> names;
        for (double r : radii) names.insert(scaleGridName("mapt", r, decimals));
        if (names.size() == radii.size()) break;
    }
    InterruptScope scope(interrupter, "multiscale area projection transform");
    MultiscaleAreaProjection<GridT> result;
    result.radii = radii;
    result.jmapt = GridT::create(ValueT(0));
    result.smapt = GridT::create(ValueT(0));
    FourierWorkspace workspace;
    for (std::size_t i = 0; i < radii.size(); ++i) {
        checkInterrupt(interrupter, static_cast<int>(100.0 * i / radii.size()));
        const double radius = radii[i];
        DoubleGrid::Ptr splat = projectArea(samples, radius, settings.voxelSize, settings.side, interrupter);
        const double scale = settings.normalize ? 1.0 / (4.0 * kPi * radius * radius) : 1.0;
        typename GridT::Ptr mapt = kernelSum<GridT>(*splat, settings.kernel, settings.kernelScale * radius, scale, interrupter,
                                                    gaussianPruneBelow(settings, radius), settings.sumMethod, workspace);
        splat.reset();
        if (i == 0) {
            result.jmapt->setTransform(mapt->transform().copy());
            result.smapt->setTransform(mapt->transform().copy());
        }
        // JMAPT = max, SMAPT = argmax radius: union the topology, then compare leaf by leaf.
        TreeT& jtree = result.jmapt->tree();
        TreeT& stree = result.smapt->tree();
        jtree.topologyUnion(mapt->tree());
        stree.topologyUnion(mapt->tree());
        openvdb::tree::LeafManager<const TreeT> leaves(mapt->tree());
        const ValueT r = static_cast<ValueT>(radius);
        leaves.foreach([&](const LeafT& mleaf, std::size_t) {
            LeafT& jleaf = *jtree.probeLeaf(mleaf.origin());
            LeafT& sleaf = *stree.probeLeaf(mleaf.origin());
            for (auto it = mleaf.cbeginValueOn(); it; ++it) {
                const openvdb::Index n = it.pos();
                if (*it > jleaf.getValue(n)) {
                    jleaf.setValueOnly(n, *it);
                    sleaf.setValueOnly(n, r);
                }
            }
        });
        if (keepScales) {
            mapt->setName(scaleGridName(settings.normalize ? "mapt" : "apt", radius, decimals));
            describe(*mapt, radius, settings);
            result.scales.push_back(mapt);
        }
    }
    AreaProjectionSettings joint = settings;
    result.jmapt->setName("jmapt");
    describe(*result.jmapt, radii.back(), joint);
    result.jmapt->removeMeta("soma_radius");
    result.smapt->setName("smapt");
    result.smapt->insertMeta("soma_quantity", openvdb::StringMetadata("radius (m) of the JMAPT maximum"));
    std::string list;
    for (double r : radii) list += (list.empty() ? "" : " ") + std::to_string(r);
    result.jmapt->insertMeta("soma_radii", openvdb::StringMetadata(list));
    result.smapt->insertMeta("soma_radii", openvdb::StringMetadata(list));
    checkInterrupt(interrupter, 100);
    return result;
}

// ---------------------------------------------------------------------------------------------
// Closed forms and the scale estimate.

double sphereCentreMapt(double R, double r, double c) { return std::abs(R - r) <= c * r ? (R / r) * (R / r) : 0.0; }

double cylinderAxisMapt(double R, double r, double c) {
    double v = c * c * r * r - (R - r) * (R - r);
    return v > 0 ? R * std::sqrt(v) / (r * r) : 0.0;
}

double sphereJmaptPeak(double c) { return (1 + c) * (1 + c); }
double sphereJmaptPeakRatio(double c) { return 1 / (1 + c); }

namespace {
double cylinderPeakU(double c) { return (3 + std::sqrt(1 + 8 * c * c)) / 4; }
} // namespace

double cylinderJmaptPeak(double c) {
    double u = cylinderPeakU(c);
    return u * std::sqrt(std::max(0.0, c * c - (u - 1) * (u - 1)));
}
double cylinderJmaptPeakRatio(double c) { return 1 / cylinderPeakU(c); }

SymmetryScale estimateSymmetryScale(const std::vector<double>& radii, const std::vector<double>& profile, double c) {
    if (radii.size() != profile.size()) throw std::invalid_argument("estimateSymmetryScale: one value per radius expected");
    SymmetryScale out;
    const std::size_t n = radii.size();
    if (n == 0) return out;
    // Weighted harmonic mean with w = MAPT R^-1/2 dR (dR: the spacing around each radius).
    double sw = 0.0, swu = 0.0;
    std::size_t peak = 0;
    for (std::size_t i = 0; i < n; ++i) {
        double m = std::max(0.0, profile[i]);
        if (m > profile[peak]) peak = i;
        double dr = n == 1 ? 1.0 : (radii[std::min(n - 1, i + 1)] - radii[i == 0 ? 0 : i - 1]) / (i == 0 || i == n - 1 ? 1.0 : 2.0);
        double w = m / std::sqrt(radii[i]) * dr;
        sw += w;
        swu += w / radii[i];
    }
    if (!(sw > 0.0)) return out;
    out.meanRadius = sw / swu;
    out.peakValue = profile[peak];
    out.peakRadius = radii[peak];
    if (peak > 0 && peak + 1 < n) {
        double a = profile[peak - 1], b = profile[peak], d = profile[peak + 1];
        double curvature = a - 2 * b + d;
        // Only a rounded peak: at the sphere's step edge a parabola would move it half a step.
        if (curvature < 0 && a >= 0.5 * b && d >= 0.5 * b) {
            double delta = std::clamp(0.5 * (a - d) / curvature, -0.5, 0.5);
            out.peakRadius = radii[peak] + delta * (delta > 0 ? radii[peak + 1] - radii[peak] : radii[peak] - radii[peak - 1]);
        }
    }
    // Bias of the mean, E[u] under density A(u) sqrt(u) on [1 - c, 1 + c]: sphere A = 1,
    // cylinder A = sqrt(c^2 - (u - 1)^2) / u.
    auto semicircle = [c](double u) { return std::sqrt(std::max(0.0, c * c - (u - 1) * (u - 1))); };
    const double lo = 1 - c, hi = 1 + c;
    const double eSphere = integrate([](double u) { return u * std::sqrt(u); }, lo, hi) /
                           integrate([](double u) { return std::sqrt(u); }, lo, hi);
    const double eCylinder = integrate([&](double u) { return semicircle(u) * std::sqrt(u); }, lo, hi) /
                             integrate([&](double u) { return semicircle(u) / std::sqrt(u); }, lo, hi);
    // Where the peak sits relative to the mean tells the shapes apart.
    const double tSphere = eSphere * sphereJmaptPeakRatio(c), tCylinder = eCylinder * cylinderJmaptPeakRatio(c);
    const double t = out.peakRadius / out.meanRadius;
    out.sphericity = std::clamp((t - tCylinder) / (tSphere - tCylinder), 0.0, 1.0);
    out.radius = out.meanRadius * (eCylinder + out.sphericity * (eSphere - eCylinder));
    return out;
}

// ---------------------------------------------------------------------------------------------

#define SOMA_APT_INSTANTIATE(GridT)                                                                                   \
    template GridT::Ptr areaKernelSum<GridT>(const DoubleGrid&, ProjectionKernel, double, double, NullInterrupter*,   \
                                             double, KernelSumMethod);                                                \
    template GridT::Ptr areaProjection<GridT>(const SurfaceSamples&, double, const AreaProjectionSettings&,          \
                                              NullInterrupter*);                                                      \
    template MultiscaleAreaProjection<GridT> multiscaleAreaProjection<GridT>(                                         \
        const SurfaceSamples&, std::vector<double>, const AreaProjectionSettings&, bool, NullInterrupter*);
SOMA_APT_INSTANTIATE(openvdb::FloatGrid)
SOMA_APT_INSTANTIATE(openvdb::DoubleGrid)
#undef SOMA_APT_INSTANTIATE

} // namespace soma::vdb
