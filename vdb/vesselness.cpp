#include "vdb/vesselness.h"
#include "geometry/vec3.h"

#include <openvdb/math/FiniteDifference.h>
#include <openvdb/tools/Morphology.h>
#include <openvdb/tree/LeafManager.h>

#include <Eigen/Eigenvalues>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soma::vdb {

namespace {

using D2 = openvdb::math::D2<openvdb::math::CD_SECOND>;

template <typename AccessorT>
openvdb::math::Mat3d hessian(AccessorT& acc, const openvdb::Coord& ijk, double invH2) {
    const double xx = D2::inX(acc, ijk), yy = D2::inY(acc, ijk), zz = D2::inZ(acc, ijk);
    const double xy = D2::inXandY(acc, ijk), xz = D2::inXandZ(acc, ijk), yz = D2::inYandZ(acc, ijk);
    return openvdb::math::Mat3d(xx, xy, xz, xy, yy, yz, xz, yz, zz) * invH2;
}

/// The voxels whose whole 3^3 stencil is active: next to the edge of a sparse grid the background
/// would read as a cliff, a huge fake Hessian that also inflates Frangi's c for the whole grid.
/// One erosion of the topology over all 26 neighbours, instead of 27 accessor tests per voxel
/// in each of the two passes (a third of the time).
template <typename TreeT>
openvdb::MaskTree stencilInterior(const TreeT& tree) {
    openvdb::MaskTree mask(tree, false, openvdb::TopologyCopy());
    mask.voxelizeActiveTiles();
    openvdb::tools::erodeActiveValues(mask, 1, openvdb::tools::NN_FACE_EDGE_VERTEX, openvdb::tools::EXPAND_TILES);
    return mask;
}

struct Eigen3 {
    double l[3];          ///< sorted by |l|, ascending
    openvdb::Vec3d along; ///< eigenvector of l[0]
};

Eigen3 eigen(const openvdb::math::Mat3d& h) {
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m(i, j) = h(i, j);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(m);
    int order[3] = {0, 1, 2};
    const auto& ev = solver.eigenvalues();
    std::sort(order, order + 3, [&](int a, int b) { return std::abs(ev[a]) < std::abs(ev[b]); });
    Eigen3 out;
    for (int i = 0; i < 3; ++i) out.l[i] = ev[order[i]];
    const auto v = solver.eigenvectors().col(order[0]);
    out.along = geometry::toVec3d(v);
    return out;
}

} // namespace

template <typename GridT>
openvdb::math::Mat3d hessianAt(const GridT& grid, const openvdb::Coord& ijk) {
    auto acc = grid.getConstAccessor();
    const double h = grid.voxelSize()[0];
    return hessian(acc, ijk, 1.0 / (h * h));
}

template <typename GridT>
Vesselness<GridT> frangiVesselness(const GridT& grid, const VesselnessSettings& settings,
                                   openvdb::util::NullInterrupter* interrupter) {
    using TreeT = typename GridT::TreeType;
    using ValueT = typename GridT::ValueType;
    const double h = grid.voxelSize()[0], invH2 = 1.0 / (h * h);
    typename TreeT::Ptr out = std::make_shared<TreeT>(grid.tree(), ValueT(0), openvdb::TopologyCopy());
    out->voxelizeActiveTiles();
    openvdb::tree::LeafManager<TreeT> leaves(*out);
    openvdb::Vec3STree::Ptr dir =
        std::make_shared<openvdb::Vec3STree>(*out, openvdb::Vec3s(0.f), openvdb::TopologyCopy());
    openvdb::tree::LeafManager<openvdb::Vec3STree> dirLeaves(*dir);

    const openvdb::MaskTree interior = stencilInterior(grid.tree());

    // c: half the largest Hessian norm (a first pass), unless given.
    double c = settings.structure;
    if (!(c > 0.0)) {
        const double maxNorm = tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(0, leaves.leafCount()), 0.0,
            [&](const tbb::blocked_range<std::size_t>& r, double best) {
            auto acc = grid.getConstAccessor();
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                const openvdb::MaskTree::LeafNodeType* in = interior.probeConstLeaf(leaves.leaf(i).origin());
                if (!in) continue;
                for (auto it = in->cbeginValueOn(); it; ++it) {
                    const auto H = hessian(acc, it.getCoord(), invH2);
                    double s = 0.0;
                    for (int a = 0; a < 3; ++a)
                        for (int b = 0; b < 3; ++b) s += H(a, b) * H(a, b);
                    best = std::max(best, std::sqrt(s));
                }
            }
            return best;
            },
            [](double a, double b) { return std::max(a, b); });
        c = 0.5 * maxNorm;
    }
    if (interrupter && interrupter->wasInterrupted(50)) throw Interrupted();
    const double a2 = 2 * settings.alpha * settings.alpha, b2 = 2 * settings.beta * settings.beta, c2 = 2 * c * c;

    // Output leaves are written one per task: values only, no topology change, no shared writes.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.leafCount()),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        auto acc = grid.getConstAccessor();
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            auto& leaf = leaves.leaf(i);
            auto* dleaf = dir->probeLeaf(leaf.origin());
            const openvdb::MaskTree::LeafNodeType* in = interior.probeConstLeaf(leaf.origin());
            for (auto it = leaf.beginValueOn(); it; ++it) {
                const bool whole = in && in->isValueOn(it.pos());
                const Eigen3 e =
                    whole ? eigen(hessian(acc, it.getCoord(), invH2)) : Eigen3{{0.0, 0.0, 0.0}, openvdb::Vec3d(0.0)};
                double v = 0.0;
                if (whole && e.l[1] < 0.0 && e.l[2] < 0.0 && c2 > 0.0) {
                    const double ra = std::abs(e.l[1]) / std::abs(e.l[2]);
                    const double rb = std::abs(e.l[0]) / std::sqrt(std::abs(e.l[1] * e.l[2]));
                    const double s2 = e.l[0] * e.l[0] + e.l[1] * e.l[1] + e.l[2] * e.l[2];
                    v = (1 - std::exp(-ra * ra / a2)) * std::exp(-rb * rb / b2) * (1 - std::exp(-s2 / c2));
                }
                it.setValue(static_cast<ValueT>(v));
                if (dleaf && v > 0.0)
                    dleaf->setValueOn(it.pos(), openvdb::Vec3s(e.along));
                else if (dleaf)
                    dleaf->setValueOff(it.pos(), openvdb::Vec3s(0.f));
            }
        }
    });
    Vesselness<GridT> result;
    result.vesselness = GridT::create(out);
    result.vesselness->setTransform(grid.transform().copy());
    result.vesselness->setName("vesselness");
    result.direction = openvdb::Vec3SGrid::create(dir);
    result.direction->setTransform(grid.transform().copy());
    result.direction->setName("direction");
    result.direction->setVectorType(openvdb::VEC_INVARIANT);
    return result;
}

Vesselness<openvdb::FloatGrid> multiscaleVesselness(const std::vector<openvdb::FloatGrid::ConstPtr>& grids,
                                                    const VesselnessSettings& settings,
                                                    openvdb::util::NullInterrupter* interrupter) {
    if (grids.empty()) throw std::invalid_argument("vesselness: no grid given");
    Vesselness<openvdb::FloatGrid> best;
    for (std::size_t i = 0; i < grids.size(); ++i) {
        if (interrupter && interrupter->wasInterrupted(int(100 * i / grids.size()))) throw Interrupted();
        Vesselness<openvdb::FloatGrid> v = frangiVesselness(*grids[i], settings);
        if (!best.vesselness) {
            best = v;
            continue;
        }
        auto bacc = best.vesselness->getAccessor();
        auto dacc = best.direction->getAccessor();
        auto vdir = v.direction->getConstAccessor();
        for (auto it = v.vesselness->cbeginValueOn(); it; ++it) {
            if (*it <= bacc.getValue(it.getCoord())) continue;
            bacc.setValue(it.getCoord(), *it);
            dacc.setValue(it.getCoord(), vdir.getValue(it.getCoord()));
        }
    }
    return best;
}

template openvdb::math::Mat3d hessianAt<openvdb::FloatGrid>(const openvdb::FloatGrid&, const openvdb::Coord&);
template Vesselness<openvdb::FloatGrid> frangiVesselness<openvdb::FloatGrid>(const openvdb::FloatGrid&,
                                                                             const VesselnessSettings&,
                                                                             openvdb::util::NullInterrupter*);

} // namespace soma::vdb
