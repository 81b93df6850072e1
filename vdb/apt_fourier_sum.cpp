// Kernel sums by FFT, for wide kernels (vdb/detail/kernel_sums.h).
//
// The sphere's direct sum pays about 8 pi r^2 updates per splat voxel, the ball's surface, and
// no exact scatter, gather or difference scheme avoids that surface term (docs/apt.md); the
// Gaussian's passes pay 2 reach + 1 taps per voxel of their dense outputs. The same sum is the
// linear convolution of the splat with the kernel, which FFTs give in O(N log N) for the N
// voxels of the box around the splat and the kernel's reach, whatever r. OpenVDB has no FFT;
// FFTW (Debian libfftw3-dev) does it.
#include "vdb/detail/kernel_sums.h"
#include "geometry/constants.h"

#include <tbb/parallel_reduce.h>

#include <fftw3.h>
#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>

namespace soma::vdb::detail {

using soma::geometry::kPi;

namespace {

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

} // namespace

FourierBox fourierBox(const CoordBBox& splatBox, int reach) {
    FourierBox box;
    box.origin = splatBox.min() - Coord(reach);
    box.output = CoordBBox(box.origin, splatBox.max() + Coord(reach));
    for (int a = 0; a < 3; ++a) box.n[std::size_t(a)] = fftLength(splatBox.dim()[a] + 2 * reach + 1);
    return box;
}

double fourierSumCost(const FourierBox& box, bool single) {
    const double n = double(box.voxels());
    return (single ? 0.6 : 1.0) * n * (std::log2(n) + 20.0);
}

namespace {

/// FFTW's API in the precision of `Real`: the transforms of a sum run in the precision of the
/// grid it fills (a FloatGrid's in single, twice the values per vector register and half the
/// memory traffic of double).
template <typename Real>
struct Fftw;
/// The specialisation for one precision: `X` is fftw3.h's name mangler of that precision
/// (FFTW_MANGLE_DOUBLE: fftw_name, FFTW_MANGLE_FLOAT: fftwf_name), as fftw3.h declares its API.
#define SOMA_FFTW_API(X, R)                                                                                            \
    template <>                                                                                                        \
    struct Fftw<R> {                                                                                                   \
        using Plan = X(plan);                                                                                          \
        using Complex = X(complex);                                                                                    \
        static constexpr auto planR2c = X(plan_dft_r2c_3d);                                                            \
        static constexpr auto planC2r = X(plan_dft_c2r_3d);                                                            \
        static constexpr auto execute = X(execute);                                                                    \
        static constexpr auto destroy = X(destroy_plan);                                                               \
        static constexpr auto withThreads = X(plan_with_nthreads);                                                     \
        static constexpr auto initThreads = X(init_threads);                                                           \
        static constexpr auto setThreadsCallback = X(threads_set_callback);                                            \
    };
SOMA_FFTW_API(FFTW_MANGLE_DOUBLE, double)
SOMA_FFTW_API(FFTW_MANGLE_FLOAT, float)
#undef SOMA_FFTW_API

/// Values below this fraction of a sum's largest are rounding, not kernel: left inactive.
template <typename Real>
constexpr double kRounding = 1e-12;
/// Single precision's rounding reached 2.3e-7 of the largest value on the body study (radii
/// 10-30 cm at 5 mm, against the double route), so values under 1e-6 of the largest are left
/// inactive: they could be rounding.
template <>
constexpr double kRounding<float> = 1e-6;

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
/// FFTW's threads in the precision of `Real`, run on TBB.
template <typename Real>
void initFftwThreads() {
    Fftw<Real>::initThreads();
    Fftw<Real>::setThreadsCallback(&tbbParallelLoop, nullptr);
}
std::mutex& fftwPlanner() {
    static std::mutex mutex;
    static std::once_flag once;
    std::call_once(once, [] {
        initFftwThreads<double>();
        initFftwThreads<float>();
    });
    return mutex;
}

using FftwBuffer = std::unique_ptr<void, FourierWorkspace::FftwFree>;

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
    if (end > begin)
        madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE); // advice only: failure is harmless
#endif
    return buffer;
}

} // namespace

void FourierWorkspace::FftwFree::operator()(void* p) const { fftw_free(p); }

void* FourierWorkspace::reserve(Buffer& buffer, std::size_t& have, std::size_t bytes) {
    if (bytes > have) {
        buffer.reset();
        have = bytes + bytes / 4;
        buffer = fftwBuffer(have);
    }
    return buffer.get();
}

namespace {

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
        return FftwPlan<>(
            [&] {
            return fftw_plan_many_r2r(1, n, rows, k, nullptr, int(stride), int(distance), k, nullptr, int(stride),
                                      int(distance), kind, FFTW_ESTIMATE | FFTW_UNALIGNED);
            },
            1);
    };
    const FftwPlan<> alongZ = plan(h2, reach + 1, 1, strideY); // slab x: rows y <= reach
    const FftwPlan<> alongY = plan(h1, h2, strideY, 1);        // slab x: every z
    const FftwPlan<> alongX = plan(h0, h2, strideX, 1);        // slab y: every z
    tbb::parallel_for(0, h0,
                      [&](int x) { std::fill(k + std::size_t(x) * strideX, k + std::size_t(x + 1) * strideX, 0.0); });
    for (int dy = 0; dy <= reach; ++dy)
        for (int dz = 0; dz <= reach; ++dz) {
            const BallStencil::Row& row = stencil.row(dy, dz);
            for (std::size_t dx = 0; dx < row.weight.size(); ++dx)
                k[dx * strideX + std::size_t(dy) * strideY + std::size_t(dz)] = row.weight[dx];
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
/// precision of the output tree's values; values times `scale`; voxels above kRounding of
/// the largest value and above `pruneBelow` (output units) are active.
template <typename TreeT, typename SpectrumRow>
std::unique_ptr<TreeT> sumFourier(const DoubleTree& splat, const FourierBox& box, const SpectrumRow& spectrumRow,
                                  double scale, double pruneBelow, FourierWorkspace& workspace,
                                  NullInterrupter* interrupter) {
    using LeafT = typename TreeT::LeafNodeType;
    using Real = typename TreeT::ValueType;
    using Complex = typename Fftw<Real>::Complex;
    const int n0 = box.n[0], n1 = box.n[1], n2 = box.n[2];
    const std::size_t row = 2 * (std::size_t(n2) / 2 + 1); // real row length of FFTW's in-place layout
    const std::size_t h2 = std::size_t(n2) / 2 + 1;
    auto at = [&](int i, int j, int k) {
        return (std::size_t(i) * std::size_t(n1) + std::size_t(j)) * row + std::size_t(k);
    };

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
    const double threshold = std::max(kRounding<Real> * largest * scale, pruneBelow);
    return buildLeaves<TreeT>(origins, scale, threshold, interrupter, [&](const Coord& origin, double(&out)[512]) {
        const Coord a = Coord::maxComponent(origin, region.min());
        const Coord b = Coord::minComponent(origin + Coord(kLeafDim - 1), region.max());
        std::fill(out, out + 512, 0.0);
        for (int x = a.x(); x <= b.x(); ++x)
            for (int y = a.y(); y <= b.y(); ++y) {
                const Real* line = data + at(x - box.origin.x(), y - box.origin.y(), 0);
                for (int z = a.z(); z <= b.z(); ++z)
                    out[LeafT::coordToOffset(Coord(x, y, z))] = line[z - box.origin.z()];
            }
        return true;
    });
}

} // namespace

/// The sphere kernel's sum by FFT: the stencil's spectrum on its octant.
template <typename TreeT>
std::unique_ptr<TreeT> ballSumFourier(const DoubleTree& splat, const BallStencil& stencil, const FourierBox& box,
                                      double scale, FourierWorkspace& workspace, NullInterrupter* interrupter) {
    const double* spectrum = stencilSpectrum(stencil, box, workspace);
    checkInterrupt(interrupter);
    const std::size_t h1 = std::size_t(box.n[1]) / 2 + 1, h2 = std::size_t(box.n[2]) / 2 + 1;
    auto spectrumRow = [&](std::size_t mi, std::size_t mj, double*) { return spectrum + (mi * h1 + mj) * h2; };
    return sumFourier<TreeT>(splat, box, spectrumRow, scale, 0.0, workspace, interrupter);
}

namespace {

/// The DFT of the even 1D kernel `w` (w[0] at 0, w[k] at +-k) wrapped onto length n, at
/// frequencies 0..n/2: real, w[0] + 2 sum_k w[k] cos(2 pi k m / n).
std::vector<double> evenKernelSpectrum(const std::vector<double>& w, int n) {
    std::vector<double> spectrum(std::size_t(n / 2 + 1));
    for (std::size_t m = 0; m < spectrum.size(); ++m) {
        double sum = w[0];
        for (std::size_t k = 1; k < w.size(); ++k)
            sum += 2.0 * w[k] * std::cos(2.0 * kPi * double(k * m % std::size_t(n)) / n);
        spectrum[m] = sum;
    }
    return spectrum;
}

} // namespace

/// The separable kernel w x w x w by FFT: its spectrum is the product of the three 1D ones.
template <typename TreeT>
std::unique_ptr<TreeT> separableSumFourier(const DoubleTree& splat, const std::vector<double>& w, const FourierBox& box,
                                           double scale, double pruneBelow, FourierWorkspace& workspace,
                                           NullInterrupter* interrupter) {
    const std::vector<double> sx = evenKernelSpectrum(w, box.n[0]), sy = evenKernelSpectrum(w, box.n[1]),
                              sz = evenKernelSpectrum(w, box.n[2]);
    auto spectrumRow = [&](std::size_t mi, std::size_t mj, double* buffer) {
        const double f = sx[mi] * sy[mj];
        for (std::size_t m = 0; m < sz.size(); ++m) buffer[m] = f * sz[m];
        return static_cast<const double*>(buffer);
    };
    return sumFourier<TreeT>(splat, box, spectrumRow, scale, pruneBelow, workspace, interrupter);
}

#define SOMA_FOURIER_INSTANTIATE(TreeT)                                                                                \
    template std::unique_ptr<TreeT> ballSumFourier<TreeT>(const DoubleTree&, const BallStencil&, const FourierBox&,    \
                                                          double, FourierWorkspace&, NullInterrupter*);                \
    template std::unique_ptr<TreeT> separableSumFourier<TreeT>(const DoubleTree&, const std::vector<double>&,          \
                                                               const FourierBox&, double, double, FourierWorkspace&,   \
                                                               NullInterrupter*);
SOMA_FOURIER_INSTANTIATE(openvdb::FloatTree)
SOMA_FOURIER_INSTANTIATE(openvdb::DoubleTree)
#undef SOMA_FOURIER_INSTANTIATE

} // namespace soma::vdb::detail
