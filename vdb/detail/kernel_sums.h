#pragma once
/// \file kernel_sums.h
/// \brief The kernel sums of the area projection transform, by route: the sphere kernel's direct
/// stencil sum, sums by FFT (FFTW) for wide kernels, and the Gaussian's three sparse 1D passes.
/// Internal to vdb/area_projection.cpp, which picks a route by the cost models below. The direct
/// and Fourier routes live in their own translation units (apt_direct_sum.cpp,
/// apt_fourier_sum.cpp), instantiated for FloatTree and DoubleTree outputs; the Gaussian's
/// passes are in gaussian_passes.h, compiled in area_projection.cpp's unit.
///
/// Every sum reads a splat (a DoubleTree of projected area, m^2 per voxel), writes a new tree of
/// the output's value type with the values times `scale`, and checks the interrupter between
/// parallel tasks (throws vdb::Interrupted).

#include "vdb/area_projection.h"

#include <openvdb/openvdb.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <atomic>
#include <memory>
#include <vector>

namespace soma::vdb::detail {

using openvdb::Coord;
using openvdb::CoordBBox;
using openvdb::DoubleTree;
using openvdb::util::NullInterrupter;

constexpr int kLeafDim = 8; // DoubleTree / FloatTree leaves are 8^3

/// \brief Throws Interrupted when asked to; `percent` >= 0 only from the calling thread.
/// \param interrupter the interrupter; null: never interrupted
/// \param percent     progress in 0-100 from the calling thread; -1 (the default) from a worker
/// \throw vdb::Interrupted when interrupter->wasInterrupted(percent) is true
inline void checkInterrupt(NullInterrupter* interrupter, int percent = -1) {
    if (interrupter && interrupter->wasInterrupted(percent)) throw Interrupted();
}

/// \brief For a task of a parallel loop: true once an earlier task stopped or the interrupter
/// asks to; then `stop` is set, so the other tasks return at once and the caller throws
/// Interrupted.
/// \param stop        shared by the loop's tasks
/// \param interrupter the interrupter; null: never interrupted
inline bool stopRequested(std::atomic<bool>& stop, NullInterrupter* interrupter) {
    if (stop || (interrupter && interrupter->wasInterrupted())) stop = true;
    return stop;
}

/// \brief Leaf origins of `tree`, in a vector (for parallel loops over leaves that do not exist yet).
/// \param tree any tree; empty: no origins
template <typename TreeT>
std::vector<Coord> leafOrigins(const TreeT& tree) {
    std::vector<Coord> origins;
    origins.reserve(tree.leafCount());
    for (auto it = tree.cbeginLeaf(); it; ++it) origins.push_back(it->origin());
    return origins;
}

/// \brief Runs `fill(origin, values) -> bool` for every origin in parallel and adds the leaves that
/// got something to a new tree; voxels whose value is positive and whose value times `scale`
/// exceeds `threshold` (>= 0) are active.
/// \param origins     the leaf origins to fill (index space)
/// \param scale       multiplies every value written
/// \param threshold   output units; 0 keeps every positive value
/// \param interrupter polled (no argument) once per task; null: never interrupted
/// \param fill        writes the leaf's 512 values (x slowest, z fastest) and returns false when
///                    it wrote nothing
/// \throw vdb::Interrupted when the interrupter asks
template <typename TreeT, typename Fill>
std::unique_ptr<TreeT> buildLeaves(const std::vector<Coord>& origins, double scale, double threshold,
                                   NullInterrupter* interrupter, const Fill& fill) {
    using LeafT = typename TreeT::LeafNodeType;
    using ValueT = typename TreeT::ValueType;
    std::vector<LeafT*> leaves(origins.size(), nullptr);
    std::atomic<bool> stop{false};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, origins.size(), 8),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        if (stopRequested(stop, interrupter)) return;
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
// The direct route (apt_direct_sum.cpp).

/// Weights of the cells at offsets (dx, dy, dz) from a ball of radius rho (in voxels): the
/// volume of the unit cell inside the ball. Stored per row (dy, dz) as a fully covered middle
/// |dx| <= interior (weight 1) and the partly covered ends w[|dx|] for |dx| > interior.
struct BallStencil {
    struct Row {
        int interior = -1;          ///< cells with |dx| <= interior have weight 1 (-1: none)
        std::vector<double> weight; ///< weight[|dx|] for |dx| in (interior, weight.size())
        /// \brief True when the row has no weight (outside the ball).
        bool empty() const { return weight.empty(); }
    };
    int reach = 0; ///< no weight beyond |offset| = reach on any axis
    std::vector<Row> rows;
    /// \brief The row at offsets (dy, dz), each in [-reach, reach].
    /// \param dy the y offset, voxels
    /// \param dz the z offset, voxels
    const Row& row(int dy, int dz) const { return rows[std::size_t((dy + reach) * (2 * reach + 1) + (dz + reach))]; }
};

/// \brief The stencil of a ball of radius `rho` voxels, reach ceil(rho + 0.5).
/// \param rho the ball's radius in voxels (sigma / voxel size), > 0
BallStencil makeBallStencil(double rho);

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
        /// \brief True when the row has neither a full middle nor a partly covered cell.
        bool empty() const { return interior < 0 && chunks == 0; }
    };
    int reach = 0, span = 1;
    std::vector<Row> rows; ///< by (dy + reach) * span + (dz + reach)
    std::vector<double> weights;
    /// \brief The rows at offset dy, indexed by dz + reach.
    /// \param dy the y offset, voxels, in [-reach, reach]
    const Row* rowsAt(int dy) const { return &rows[std::size_t((dy + reach) * span)]; }
};

/// \brief The stencil's rows packed for the inner loop of ballSum.
/// \param stencil from makeBallStencil
PackedBall packBall(const BallStencil& stencil);

/// \brief The sphere kernel sum: one task per output column of leaves, no shared writes.
/// \param splatTree   projected area, m^2 per voxel
/// \param ball        the packed stencil (packBall)
/// \param scale       multiplies every sum
/// \param interrupter polled once per task; null: never interrupted
/// \throw vdb::Interrupted when the interrupter asks
template <typename TreeT>
std::unique_ptr<TreeT> ballSum(const DoubleTree& splatTree, const PackedBall& ball, double scale,
                               NullInterrupter* interrupter);

// ---------------------------------------------------------------------------------------------
// The Fourier route (apt_fourier_sum.cpp).

/// The dense box of a Fourier sum: the splat's bounding box grown by the reach on every side, then
/// by at least one voxel more, so that the circular convolution wraps nothing onto the output.
struct FourierBox {
    Coord origin;           ///< index of the box's first voxel
    std::array<int, 3> n{}; ///< lengths, fftLength each
    CoordBBox output;       ///< where the kernel reaches: the splat's box grown by the reach
    /// \brief The box's voxel count, n0 n1 n2.
    std::size_t voxels() const { return std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]); }
};

/// \brief The Fourier box of a splat: lengths the smallest even 2-3-5-7-smooth numbers that hold
/// the splat's box plus 2 reach + 1 voxels.
/// \param splatBox the splat's active bounding box (index space)
/// \param reach    the kernel's reach, voxels
FourierBox fourierBox(const CoordBBox& splatBox, int reach);

/// Boxes above this many voxels go to the direct sum, to bound memory: a box is held in doubles
/// (singles for a FloatGrid), its spectrum in an eighth of that, 1.2 GB together at the limit.
constexpr std::size_t kMaxFourierVoxels = std::size_t(1) << 27;

/// The Fourier route's two buffers, kept across the radii of a multiscale transform: faulting in
/// fresh pages costs more than the transforms (zeroing a new 230 MB buffer: 0.28 s, against
/// 0.13 s for the forward FFT into it). Grown by a quarter more than asked, so that the growing
/// boxes of ascending radii reallocate rarely.
class FourierWorkspace {
public:
    /// \brief The data buffer, grown to hold `count` values (its contents are not kept on growth).
    /// \param count values of Real (float or double)
    /// \throw std::bad_alloc when fftw_malloc fails
    template <typename Real>
    Real* data(std::size_t count) {
        return static_cast<Real*>(reserve(data_, dataBytes_, count * sizeof(Real)));
    }
    /// \brief The spectrum buffer, grown to hold `count` doubles (contents not kept on growth).
    /// \param count doubles
    /// \throw std::bad_alloc when fftw_malloc fails
    double* spectrum(std::size_t count) {
        return static_cast<double*>(reserve(spectrum_, spectrumBytes_, count * sizeof(double)));
    }

    /// Frees a buffer of fftw_malloc.
    struct FftwFree {
        /// \brief fftw_free(p).
        /// \param p a buffer of fftw_malloc, or null
        void operator()(void* p) const;
    };

private:
    using Buffer = std::unique_ptr<void, FftwFree>;
    static void* reserve(Buffer& buffer, std::size_t& have, std::size_t bytes);
    Buffer data_, spectrum_;
    std::size_t dataBytes_ = 0, spectrumBytes_ = 0;
};

/// \brief The sphere kernel's sum by FFT: the stencil's spectrum on its octant.
/// \param splat       projected area, m^2 per voxel
/// \param stencil     the ball (makeBallStencil)
/// \param box         the splat's Fourier box (fourierBox with the stencil's reach)
/// \param scale       multiplies every sum
/// \param workspace   the buffers, reused across calls
/// \param interrupter checked between the passes; null: never interrupted
/// \throw std::runtime_error when FFTW cannot plan; std::bad_alloc when a buffer cannot be had
/// \throw vdb::Interrupted when the interrupter asks
template <typename TreeT>
std::unique_ptr<TreeT> ballSumFourier(const DoubleTree& splat, const BallStencil& stencil, const FourierBox& box,
                                      double scale, FourierWorkspace& workspace, NullInterrupter* interrupter);

/// \brief The separable kernel w x w x w by FFT (w[0] at 0, w[k] at +-k): its spectrum is the product of
/// the three 1D ones; voxels above `pruneBelow` (output units) are active.
/// \param splat       projected area, m^2 per voxel
/// \param w           the 1D kernel's weights at offsets 0..reach
/// \param box         the splat's Fourier box (fourierBox with reach w.size() - 1)
/// \param scale       multiplies every sum
/// \param pruneBelow  output units, >= 0 (values below 1e-12, single 1e-6, of the largest also stay
///                    inactive)
/// \param workspace   the buffers, reused across calls
/// \param interrupter checked between the passes; null: never interrupted
/// \throw std::runtime_error when FFTW cannot plan; std::bad_alloc when a buffer cannot be had
/// \throw vdb::Interrupted when the interrupter asks
template <typename TreeT>
std::unique_ptr<TreeT> separableSumFourier(const DoubleTree& splat, const std::vector<double>& w, const FourierBox& box,
                                           double scale, double pruneBelow, FourierWorkspace& workspace,
                                           NullInterrupter* interrupter);

// ---------------------------------------------------------------------------------------------
// The cost models, by which area_projection.cpp chooses a route.

/// Cost models in nanoseconds of one core, fitted to the body study (docs/apt.md: 5 mm voxels,
/// radii 2-30 cm, where the routes cost the same at r = 6-8 voxels): the direct sum per stencil
/// update; the Fourier sum per box voxel, its three transforms growing with log2 N, plus the
/// passes that zero, fill, multiply and read the box, in double precision; single precision (a
/// FloatGrid's sum) at 0.6 of that, the ratio of the two routes' times on the body study at
/// r = 6-10 voxels.
///
/// \brief The direct sum's cost, ns: 0.7 per stencil update, updates per splat voxel from `ball`.
/// \param splatVoxels the splat's active voxel count
/// \param ball        the packed stencil
double directSumCost(std::size_t splatVoxels, const PackedBall& ball);
/// \brief The Fourier sum's cost, ns: N (log2 N + 20) for a box of N voxels, 0.6 of it in single.
/// \param box    the Fourier box
/// \param single true for a FloatGrid output (single-precision transforms)
double fourierSumCost(const FourierBox& box, bool single);

} // namespace soma::vdb::detail
