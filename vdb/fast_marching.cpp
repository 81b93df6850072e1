#include "vdb/fast_marching.h"

#include <openvdb/tools/Count.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tree/LeafManager.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <stdexcept>
#include <unordered_map>

namespace soma::vdb {

namespace {

using openvdb::Coord;
using openvdb::Vec3d;
using VoxelId = std::int64_t;

constexpr VoxelId kStride[3] = {64, 8, 1}; // LeafNode::coordToOffset: x << 6 | y << 3 | z
constexpr int kShift[3] = {6, 3, 0};
constexpr double kInf = std::numeric_limits<double>::infinity();

// Seeded: a start voxel waiting in the heap whose exact value no update may lower (second-order
// extrapolation next to a point source undershoots).
enum State : std::uint8_t { Outside, Far, Trial, Seeded, Known };

struct CoordHash {
    std::size_t operator()(const Coord& c) const {
        // Unsigned arithmetic: a negative coordinate converts modulo 2^64, no signed overflow.
        return static_cast<std::size_t>(c.x()) * 73856093u ^ static_cast<std::size_t>(c.y()) * 19349663u ^
               static_cast<std::size_t>(c.z()) * 83492791u;
    }
};

/// The domain as flat arrays indexed by voxel id = leaf * 512 + offset, so the marching loop
/// never touches a tree accessor: a neighbour is an add, or one table look-up at a leaf face.
template <typename TreeT>
class Domain {
public:
    using LeafT = typename TreeT::LeafNodeType;

    explicit Domain(TreeT& tree) {
        openvdb::tree::LeafManager<TreeT> manager(tree);
        leaves_.resize(manager.leafCount());
        for (std::size_t i = 0; i < leaves_.size(); ++i) {
            leaves_[i] = &manager.leaf(i);
            index_[leaves_[i]->origin()] = static_cast<int>(i);
        }
        const std::size_t n = leaves_.size();
        faceNeighbours_.assign(6 * n, -1);
        speed.resize(n * LeafT::SIZE);
        state.resize(n * LeafT::SIZE);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) initialiseLeaf(i);
        });
    }

    std::size_t leafCount() const { return leaves_.size(); }
    LeafT& leaf(std::size_t i) const { return *leaves_[i]; }

    VoxelId neighbour(VoxelId id, int axis, int dir) const {
        const int offset = static_cast<int>(id & 511);
        const int moved = ((offset >> kShift[axis]) & 7) + dir;
        if (moved >= 0 && moved < 8) return id + dir * kStride[axis];
        const int next = faceNeighbours_[6 * (id >> 9) + 2 * axis + (dir > 0 ? 1 : 0)];
        if (next < 0) return -1;
        return static_cast<VoxelId>(next) * 512 + offset - dir * 7 * kStride[axis];
    }

    VoxelId find(const Coord& ijk) const {
        auto it = index_.find(ijk & ~7);
        if (it == index_.end()) return -1;
        return static_cast<VoxelId>(it->second) * 512 + LeafT::coordToOffset(ijk);
    }

    std::vector<float> speed;
    std::vector<std::uint8_t> state;

private:
    void initialiseLeaf(std::size_t i) {
        const LeafT& leaf = *leaves_[i];
        for (int f = 0; f < 6; ++f) {
            Coord origin = leaf.origin();
            origin[f / 2] += (f % 2 ? 1 : -1) * static_cast<int>(LeafT::DIM);
            auto it = index_.find(origin);
            if (it != index_.end()) faceNeighbours_[6 * i + f] = it->second;
        }
        for (openvdb::Index o = 0; o < LeafT::SIZE; ++o) {
            const double v = static_cast<double>(leaf.getValue(o));
            const std::size_t id = i * LeafT::SIZE + o;
            speed[id] = static_cast<float>(v);
            state[id] = leaf.isValueOn(o) && v > 0.0 && std::isfinite(v) ? Far : Outside;
        }
    }

    std::vector<LeafT*> leaves_;
    std::unordered_map<Coord, int, CoordHash> index_;
    std::vector<int> faceNeighbours_;
};

/// One upwind term of the discrete eikonal equation: a (T - value)^2.
struct Term {
    double value, weight;
};

/// The largest root of sum a_i (T - v_i)^2 = rhs using the smallest terms that stay upwind;
/// NaN when including a term leaves no real root (second order then falls back to first).
double solveUpwind(Term* terms, int count, double rhs) {
    std::sort(terms, terms + count, [](const Term& a, const Term& b) { return a.value < b.value; });
    double t = terms[0].value + std::sqrt(rhs / terms[0].weight);
    double A = terms[0].weight, B = terms[0].weight * terms[0].value,
           C = terms[0].weight * terms[0].value * terms[0].value;
    for (int k = 1; k < count && t > terms[k].value; ++k) {
        A += terms[k].weight;
        B += terms[k].weight * terms[k].value;
        C += terms[k].weight * terms[k].value * terms[k].value;
        const double disc = B * B - A * (C - rhs);
        if (disc < 0.0) return std::nan("");
        t = (B + std::sqrt(disc)) / A;
    }
    return t;
}

template <typename TreeT>
class Marcher {
public:
    Marcher(Domain<TreeT>& domain, double voxelSize, bool secondOrder)
        : d_(domain), h2_(voxelSize * voxelSize), second_(secondOrder), time(domain.state.size(), kInf) {}

    void seed(VoxelId id, double t) {
        if (id < 0 || d_.state[id] == Outside || t >= time[id]) return;
        time[id] = t;
        d_.state[id] = Seeded;
        heap_.push({t, id});
    }

    /// Accepts voxels in order of arrival until the heap empties, `stop` says so, or maxTime.
    template <typename StopFn, typename ProgressFn>
    void run(double maxTime, StopFn&& stop, ProgressFn&& progress) {
        std::size_t accepted = 0;
        while (!heap_.empty()) {
            const auto [t, id] = heap_.top();
            heap_.pop();
            if (d_.state[id] == Known || t > time[id]) continue; // a stale entry
            if (t > maxTime) break;
            d_.state[id] = Known;
            if (++accepted % 8192 == 0) progress(accepted);
            if (stop(id)) break;
            for (int axis = 0; axis < 3; ++axis)
                for (int dir = -1; dir <= 1; dir += 2) relax(d_.neighbour(id, axis, dir));
        }
    }

private:
    void relax(VoxelId id) {
        if (id < 0 || d_.state[id] == Outside || d_.state[id] == Known || d_.state[id] == Seeded) return;
        const double rhs = h2_ / (static_cast<double>(d_.speed[id]) * d_.speed[id]);
        double t = second_ ? update(id, rhs, true) : kInf;
        if (!(t < kInf)) t = update(id, rhs, false);
        if (t < time[id]) {
            time[id] = t;
            d_.state[id] = Trial;
            heap_.push({t, id});
        }
    }

    double update(VoxelId id, double rhs, bool second) const {
        Term terms[3];
        int count = 0;
        for (int axis = 0; axis < 3; ++axis) {
            Term best{kInf, 1.0};
            double nearest = kInf; // the upwind neighbour is the smaller first-order value
            for (int dir = -1; dir <= 1; dir += 2) {
                const VoxelId m = d_.neighbour(id, axis, dir);
                if (m < 0 || d_.state[m] != Known || time[m] >= nearest) continue;
                nearest = time[m];
                best = {time[m], 1.0};
                if (!second) continue;
                const VoxelId m2 = d_.neighbour(m, axis, dir);
                // (3T - 4T1 + T2) / 2h needs a monotone pair of known upwind values.
                if (m2 >= 0 && d_.state[m2] == Known && time[m2] <= time[m])
                    best = {(4.0 * time[m] - time[m2]) / 3.0, 9.0 / 4.0};
            }
            if (best.value < kInf) terms[count++] = best;
        }
        if (count == 0) return kInf;
        const double t = solveUpwind(terms, count, rhs);
        return std::isnan(t) ? kInf : t;
    }

    Domain<TreeT>& d_;
    double h2_;
    bool second_;
    std::priority_queue<std::pair<double, VoxelId>, std::vector<std::pair<double, VoxelId>>, std::greater<>> heap_;

public:
    std::vector<double> time;
};

/// Whether an index-space point converts to a Coord without overflowing int (undefined behaviour).
bool inIndexRange(const Vec3d& p) { return std::abs(p[0]) < 1e9 && std::abs(p[1]) < 1e9 && std::abs(p[2]) < 1e9; }

double uniformVoxelSize(const openvdb::math::Transform& xform) {
    const Vec3d v = xform.voxelSize();
    if (!xform.isLinear() || std::abs(v[0] - v[1]) > 1e-9 * v[0] || std::abs(v[0] - v[2]) > 1e-9 * v[0])
        throw std::invalid_argument("fast marching needs a linear transform with cubic voxels");
    return v[0];
}

} // namespace

template <typename GridT>
typename GridT::Ptr fastMarching(const GridT& speed, const FastMarchingSeeds& seeds,
                                 const FastMarchingSettings& settings, openvdb::util::NullInterrupter* interrupter) {
    using TreeT = typename GridT::TreeType;
    using ValueT = typename GridT::ValueType;
    const double h = uniformVoxelSize(speed.transform());
    // A voxelised copy: the domain's arrays index leaf voxels, and the copy becomes the result.
    typename TreeT::Ptr tree = std::make_shared<TreeT>(speed.tree());
    tree->voxelizeActiveTiles();
    Domain<TreeT> domain(*tree);
    Marcher<TreeT> marcher(domain, h, settings.order == FastMarchingOrder::Second);

    std::size_t seeded = 0;
    auto seedAt = [&](VoxelId id, double t) {
        if (id >= 0 && domain.state[id] != Outside) ++seeded;
        marcher.seed(id, t);
    };
    for (const Vec3d& world : seeds.points) {
        // Voxels near the point start at their exact distance, so the front leaves the seed
        // with the right sub-voxel shape instead of a voxel's diamond (at least the 8 around it).
        const double radius = std::max(settings.seedRadiusVoxels, 1.75);
        const int reach = static_cast<int>(std::ceil(radius)) + 1;
        const Vec3d p = speed.transform().worldToIndex(world);
        if (!inIndexRange(p)) continue;
        const Coord base = Coord::floor(p);
        for (int i = -reach; i <= reach; ++i)
            for (int j = -reach; j <= reach; ++j)
                for (int k = -reach; k <= reach; ++k) {
                    const Coord c = base.offsetBy(i, j, k);
                    const double dist = (c.asVec3d() - p).length();
                    const VoxelId id = domain.find(c);
                    if (dist > radius || id < 0 || domain.state[id] == Outside) continue;
                    seedAt(id, h * dist / domain.speed[id]);
                }
    }
    if (seeds.region) {
        for (auto it = seeds.region->cbeginValueOn(); it; ++it) {
            const openvdb::CoordBBox box = it.getBoundingBox();
            for (auto c = box.begin(); c; ++c) seedAt(domain.find(*c), 0.0);
        }
    }
    if (seeded == 0) throw std::invalid_argument("fast marching: no seed lies on an active voxel with positive speed");

    std::vector<VoxelId> stopIds;
    for (const Vec3d& world : settings.stopPoints) {
        if (!inIndexRange(speed.transform().worldToIndex(world))) continue;
        const VoxelId id = domain.find(speed.transform().worldToIndexCellCentered(world));
        if (id >= 0 && domain.state[id] != Outside) stopIds.push_back(id);
    }
    std::size_t domainSize = 0;
    for (std::uint8_t s : domain.state) domainSize += s != Outside;
    auto stop = [&](VoxelId) {
        if (stopIds.empty()) return false;
        for (VoxelId id : stopIds)
            if (domain.state[id] != Known) return false;
        return true;
    };
    auto progress = [&](std::size_t accepted) {
        if (interrupter &&
            interrupter->wasInterrupted(static_cast<int>(100.0 * accepted / std::max<std::size_t>(domainSize, 1))))
            throw Interrupted();
    };
    marcher.run(settings.maxTime, stop, progress);

    // Unreached voxels become inactive at the +inf background; accepted ones carry T.
    const ValueT inf = std::numeric_limits<ValueT>::infinity();
    tree->root().setBackground(inf, true);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, domain.leafCount()),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            auto& leaf = domain.leaf(i);
            for (openvdb::Index o = 0; o < TreeT::LeafNodeType::SIZE; ++o) {
                const std::size_t id = i * TreeT::LeafNodeType::SIZE + o;
                if (domain.state[id] == Known)
                    leaf.setValueOn(o, static_cast<ValueT>(marcher.time[id]));
                else
                    leaf.setValueOff(o, inf);
            }
        }
    });
    openvdb::tools::pruneInactive(*tree); // prune(tolerance) would merge distinct times
    typename GridT::Ptr result = GridT::create(tree);
    result->setTransform(speed.transform().copy());
    result->setName("arrival_time");
    result->setGridClass(openvdb::GRID_UNKNOWN);
    return result;
}

double MinimalPath::length() const {
    double sum = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i) sum += (points[i] - points[i - 1]).length();
    return sum;
}

template <typename GridT>
MinimalPath minimalPath(const GridT& arrival, const Vec3d& target, const std::vector<Vec3d>& seedPoints,
                        const MinimalPathSettings& settings) {
    const auto& xform = arrival.transform();
    auto acc = arrival.getConstAccessor();
    auto timeAt = [&](const Coord& c, double& t) {
        typename GridT::ValueType v;
        if (!acc.probeValue(c, v)) return false;
        t = static_cast<double>(v);
        return std::isfinite(t);
    };
    // Central differences where both sides are reached, one-sided next to unreached voxels.
    auto voxelGradient = [&](const Coord& c, Vec3d& g) {
        double t0;
        if (!timeAt(c, t0)) return false;
        for (int axis = 0; axis < 3; ++axis) {
            Coord lo = c, hi = c;
            --lo[axis];
            ++hi[axis];
            double tl, th;
            const bool l = timeAt(lo, tl), u = timeAt(hi, th);
            g[axis] = l && u ? 0.5 * (th - tl) : u ? th - t0 : l ? t0 - tl : 0.0;
        }
        return true;
    };
    auto gradient = [&](const Vec3d& x) {
        const Coord base = Coord::floor(x);
        const Vec3d f = x - base.asVec3d();
        Vec3d sum(0.0);
        double weights = 0.0;
        for (int corner = 0; corner < 8; ++corner) {
            const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
            const double w = (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]);
            Vec3d g;
            if (w <= 0.0 || !voxelGradient(base.offsetBy(dx, dy, dz), g)) continue;
            sum += w * g;
            weights += w;
        }
        return weights > 0.0 ? sum / weights : Vec3d(0.0);
    };

    MinimalPath path;
    Vec3d x = xform.worldToIndex(target);
    path.points.push_back(target);
    double lastCheck = kInf;
    if (!inIndexRange(x) || !timeAt(Coord::round(x), path.arrivalTime)) return path; // never reached
    lastCheck = path.arrivalTime;
    std::vector<Vec3d> seeds;
    for (const Vec3d& s : seedPoints) seeds.push_back(xform.worldToIndex(s));
    for (int step = 0; step < settings.maxSteps; ++step) {
        for (std::size_t i = 0; i < seeds.size(); ++i) {
            if ((seeds[i] - x).length() <= settings.seedToleranceVoxels) {
                path.points.push_back(seedPoints[i]);
                path.reachedSeed = true;
                return path;
            }
        }
        double t;
        if (timeAt(Coord::round(x), t) && t == 0.0) { // inside a region seed
            path.reachedSeed = true;
            return path;
        }
        const Vec3d g = gradient(x);
        const double norm = g.length();
        if (!(norm > 1e-300)) return path;
        x -= (settings.stepVoxels / norm) * g;
        if (!inIndexRange(x)) return path;
        path.points.push_back(xform.indexToWorld(x));
        // Ten voxels of travel must lower T, or the descent is circling on a flat or broken field.
        if ((step + 1) % static_cast<int>(std::ceil(10.0 / settings.stepVoxels)) == 0) {
            if (!timeAt(Coord::round(x), t) || t >= lastCheck) return path;
            lastCheck = t;
        }
    }
    return path;
}

std::vector<Vec3d> resamplePolyline(const std::vector<Vec3d>& points, double spacing) {
    if (points.size() < 2 || !(spacing > 0.0)) return points;
    std::vector<Vec3d> out{points.front()};
    double carried = 0.0; // arc length since the last kept point
    for (std::size_t i = 1; i < points.size(); ++i) {
        const Vec3d a = points[i - 1], b = points[i];
        const double len = (b - a).length();
        double at = spacing - carried; // where along this segment the next point falls
        while (at <= len) {
            out.push_back(a + (b - a) * (at / len));
            at += spacing;
        }
        carried = len - (at - spacing);
    }
    if ((out.back() - points.back()).length() > 1e-3 * spacing) {
        if ((out.back() - points.back()).length() < 0.5 * spacing && out.size() > 1)
            out.back() = points.back();
        else
            out.push_back(points.back());
    }
    return out;
}

template openvdb::FloatGrid::Ptr fastMarching<openvdb::FloatGrid>(const openvdb::FloatGrid&, const FastMarchingSeeds&,
                                                                  const FastMarchingSettings&,
                                                                  openvdb::util::NullInterrupter*);
template openvdb::DoubleGrid::Ptr fastMarching<openvdb::DoubleGrid>(const openvdb::DoubleGrid&,
                                                                    const FastMarchingSeeds&,
                                                                    const FastMarchingSettings&,
                                                                    openvdb::util::NullInterrupter*);
template MinimalPath minimalPath<openvdb::FloatGrid>(const openvdb::FloatGrid&, const Vec3d&, const std::vector<Vec3d>&,
                                                     const MinimalPathSettings&);
template MinimalPath minimalPath<openvdb::DoubleGrid>(const openvdb::DoubleGrid&, const Vec3d&,
                                                      const std::vector<Vec3d>&, const MinimalPathSettings&);

openvdb::FloatGrid::Ptr symmetrySpeed(const openvdb::FloatGrid& jmapt, double floor) {
    const openvdb::math::MinMax<float> values = openvdb::tools::minMax(jmapt.tree()); // zeros for an empty grid
    const float lo = values.min(), hi = values.max();
    openvdb::FloatGrid::Ptr speed = jmapt.deepCopy();
    const double range = hi > lo ? hi - lo : 1.0;
    for (auto it = speed->beginValueOn(); it; ++it) {
        const double m = floor + (1.0 - floor) * std::clamp((*it - lo) / range, 0.0, 1.0);
        it.setValue(static_cast<float>(m * m));
    }
    speed->setName("rsg_speed");
    return speed;
}

} // namespace soma::vdb
