// Area Projection Transform: the splat of projected area, the kernel sum by the cheapest route
// (vdb/detail/kernel_sums.h has the routes), and the multiscale joint grids.
#include "vdb/area_projection.h"
#include "vdb/detail/gaussian_passes.h"
#include "vdb/detail/kernel_sums.h"
#include "geometry/constants.h"

#include <openvdb/tools/Merge.h>
#include <openvdb/tree/LeafManager.h>
#include <openvdb/tree/NodeManager.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <set>
#include <type_traits>

namespace soma::vdb {

using openvdb::Coord;
using openvdb::CoordBBox;
using openvdb::DoubleGrid;
using openvdb::DoubleTree;
using openvdb::Vec3d;
using openvdb::util::NullInterrupter;
using namespace detail;

namespace {

using soma::geometry::kPi;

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

/// Sums per-thread trees into one (docs/platform.md: merge with Steal is the fastest).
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

template <typename GridT>
void describe(GridT& grid, double radius, const AreaProjectionSettings& settings) {
    grid.insertMeta("soma_radius", openvdb::DoubleMetadata(radius));
    grid.insertMeta("soma_kernel",
                    openvdb::StringMetadata(settings.kernel == ProjectionKernel::Sphere ? "sphere" : "gaussian"));
    grid.insertMeta("soma_kernel_scale", openvdb::DoubleMetadata(settings.kernelScale));
    const char* side = settings.side == ProjectionSide::Inward    ? "inward"
                       : settings.side == ProjectionSide::Outward ? "outward"
                                                                  : "both";
    grid.insertMeta("soma_side", openvdb::StringMetadata(side));
    grid.insertMeta("soma_quantity",
                    openvdb::StringMetadata(settings.normalize ? "MAPT (area / 4 pi R^2)" : "APT (m^2)"));
}

/// settings.gaussianTolerance (MAPT units) in the output's units at `radius`.
double gaussianPruneBelow(const AreaProjectionSettings& s, double radius) {
    return s.normalize ? s.gaussianTolerance : s.gaussianTolerance * 4.0 * kPi * radius * radius;
}

void checkSettings(const AreaProjectionSettings& s) {
    if (!(s.gaussianTolerance >= 0.0))
        throw std::invalid_argument("area projection: the Gaussian tolerance must be >= 0");
    if (!(s.voxelSize > 0.0)) throw std::invalid_argument("area projection: voxel size must be positive");
    if (!(s.kernelScale > 0.0 && s.kernelScale < 1.0))
        throw std::invalid_argument("area projection: kernel scale c must be in (0, 1)");
}

} // namespace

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
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, samples.size(), 8192),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        if (stopRequested(stop, interrupter)) return;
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
            throw std::invalid_argument("areaKernelSum: the box of a Fourier sum would hold " +
                                        std::to_string(box.voxels()) + " voxels, more than the " +
                                        std::to_string(kMaxFourierVoxels) + " allowed");
        return std::nullopt;
    }
    if (method == KernelSumMethod::Automatic && !(fourierSumCost(box, single) < directCost())) return std::nullopt;
    return box;
}

/// areaKernelSum, with the Fourier route's buffers from `workspace`.
template <typename GridT>
typename GridT::Ptr kernelSum(const DoubleGrid& splat, ProjectionKernel kernel, double sigma, double scale,
                              NullInterrupter* interrupter, double pruneBelow, KernelSumMethod method,
                              FourierWorkspace& workspace) {
    using TreeT = typename GridT::TreeType;
    const double voxel = splat.voxelSize()[0];
    if (!(sigma > 0.0)) throw std::invalid_argument("areaKernelSum: sigma must be positive");
    if (!(pruneBelow >= 0.0)) throw std::invalid_argument("areaKernelSum: the pruning tolerance must be >= 0");
    const double rho = sigma / voxel;                                         // kernel radius in voxels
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
        if (const auto box =
                chooseFourier(splat, reach, method, single, [&] { return passesSumCost(splat.tree(), reach); }))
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
    typename GridT::Ptr grid =
        areaKernelSum<GridT>(*splat, settings.kernel, settings.kernelScale * radius, scale, interrupter,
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
    if (radii.empty() || !(radii.front() > 0.0))
        throw std::invalid_argument("multiscale area projection: radii must be positive");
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
        typename GridT::Ptr mapt =
            kernelSum<GridT>(*splat, settings.kernel, settings.kernelScale * radius, scale, interrupter,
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
        leaves.foreach ([&](const LeafT& mleaf, std::size_t) {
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

#define SOMA_APT_INSTANTIATE(GridT)                                                                                    \
    template GridT::Ptr areaKernelSum<GridT>(const DoubleGrid&, ProjectionKernel, double, double, NullInterrupter*,    \
                                             double, KernelSumMethod);                                                 \
    template GridT::Ptr areaProjection<GridT>(const SurfaceSamples&, double, const AreaProjectionSettings&,            \
                                              NullInterrupter*);                                                       \
    template MultiscaleAreaProjection<GridT> multiscaleAreaProjection<GridT>(                                          \
        const SurfaceSamples&, std::vector<double>, const AreaProjectionSettings&, bool, NullInterrupter*);
SOMA_APT_INSTANTIATE(openvdb::FloatGrid)
SOMA_APT_INSTANTIATE(openvdb::DoubleGrid)
#undef SOMA_APT_INSTANTIATE

} // namespace soma::vdb
