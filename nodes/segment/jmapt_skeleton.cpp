// A curve skeleton from the JMAPT's centerlines, joined into one tree (see jmapt_skeleton.h).
#include "nodes/segment/jmapt_skeleton.h"

#include "geometry/vec3.h"
#include "vdb/area_projection.h"
#include "vdb/fast_marching.h"
#include "vdb/mesh_volume.h"
#include "vdb/vesselness.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace soma::segment {
namespace {

using openvdb::Vec3d;

std::vector<double> radiiOf(const JmaptSkeletonOptions& o) {
    if (!(o.minRadius > 0) || !(o.maxRadius >= o.minRadius) || !(o.radiusStep > 0) || !(o.voxel > 0))
        throw std::invalid_argument(
            "jmapt skeleton: voxel, radii and step must be positive, the largest radius no smaller than the smallest");
    std::vector<double> radii;
    const int steps = int(std::floor((o.maxRadius - o.minRadius) / o.radiusStep + 1e-9));
    for (int i = 0; i <= steps; ++i) radii.push_back(o.minRadius + i * o.radiusStep);
    return radii;
}

/// The tree as it grows: the graph and its nodes' world positions.
class Tree {
public:
    std::uint32_t add(const Vec3d& p) {
        at_.push_back(p);
        return graph_.addNode(geometry::toVec3f(p));
    }
    /// The line's nodes as one polyline; their indices.
    std::vector<std::uint32_t> addLine(const std::vector<Vec3d>& points) {
        std::vector<std::uint32_t> nodes;
        for (const Vec3d& p : points) nodes.push_back(add(p));
        if (nodes.size() >= 2) graph_.addPolyline(nodes);
        return nodes;
    }
    /// The join from `from` (a node of the new line) along `path` to the nearest of the first
    /// `oldNodes` nodes (the tree before the line), which becomes a junction.
    void addJoin(std::uint32_t from, const std::vector<Vec3d>& path, std::size_t oldNodes) {
        std::uint32_t to = 0;
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t n = 0; n < oldNodes; ++n)
            if (const double d = (at_[n] - path.back()).lengthSqr(); d < nearest) nearest = d, to = std::uint32_t(n);
        std::vector<std::uint32_t> nodes{from};
        for (std::size_t k = 1; k + 1 < path.size(); ++k) nodes.push_back(add(path[k]));
        nodes.push_back(to);
        graph_.addPolyline(std::move(nodes));
    }
    const std::vector<Vec3d>& points() const { return at_; }
    nodes::ShapeGraph& graph() { return graph_; }

private:
    nodes::ShapeGraph graph_;
    std::vector<Vec3d> at_;
};

/// The minimal path from `target` down the arrival time `time` to the tree, a voxel apart;
/// nullopt where the descent stalls.
std::optional<std::vector<Vec3d>> pathToTree(const openvdb::FloatGrid& time, const Vec3d& target, const Tree& tree,
                                             double voxel) {
    const vdb::MinimalPath path = vdb::minimalPath(time, target, tree.points());
    if (!path.reachedSeed) return std::nullopt;
    return vdb::resamplePolyline(path.points, voxel);
}

/// The tube radius the MAPT's profile across scales gives at a point (vdb::estimateSymmetryScale).
class TubeRadius {
public:
    explicit TubeRadius(const vdb::MultiscaleAreaProjection<openvdb::FloatGrid>& mapt)
        : mapt_(mapt), profile_(mapt.scales.size()) {
        for (const auto& grid : mapt.scales) scales_.push_back(grid->getConstAccessor());
    }
    double at(const Vec3d& p) {
        const openvdb::Coord c = mapt_.jmapt->transform().worldToIndexCellCentered(p);
        for (std::size_t s = 0; s < scales_.size(); ++s) profile_[s] = scales_[s].getValue(c);
        return vdb::estimateSymmetryScale(mapt_.radii, profile_).radius;
    }
    /// The median along a line.
    double median(const std::vector<Vec3d>& points) {
        std::vector<double> r;
        for (const Vec3d& p : points) r.push_back(at(p));
        std::nth_element(r.begin(), r.begin() + long(r.size() / 2), r.end());
        return r.empty() ? 0.0 : r[r.size() / 2];
    }

private:
    const vdb::MultiscaleAreaProjection<openvdb::FloatGrid>& mapt_;
    std::vector<openvdb::FloatGrid::ConstAccessor> scales_;
    std::vector<double> profile_;
};

/// TEASAR's step (Sato et al. 2000) on the JMAPT: the voxel inside the mesh farthest from the
/// tree (geodesic distance inside) that lies more than two tube radii from the tree, the radius
/// of the tree's nearest node (a bump within that of a wide trunk is no branch), joins it by the
/// minimal path under the symmetry speed. It adds what the centerlines miss: parts that are
/// blobs, not tubes (the head, hands, feet), and a second limb of a region that gave only one line.
std::size_t addBranches(Tree& tree, const vdb::TriangleSoup& soup, const openvdb::FloatGrid& speed, TubeRadius& radius,
                        const JmaptSkeletonOptions& options, openvdb::util::NullInterrupter* interrupter) {
    openvdb::FloatGrid::Ptr inside = vdb::meshToFilledSignedDistance(soup, options.voxel, 1.0);
    for (auto it = inside->beginValueOn(); it; ++it)
        it.setValue(*it < 0.f ? 1.f : 0.f); // unit speed inside, walls outside
    std::vector<double> treeRadius;
    std::size_t added = 0;
    for (; added < options.maxBranches; ++added) {
        while (treeRadius.size() < tree.points().size())
            treeRadius.push_back(radius.at(tree.points()[treeRadius.size()]));
        vdb::FastMarchingSeeds seeds;
        seeds.points = tree.points();
        openvdb::FloatGrid::Ptr distance;
        try {
            distance = vdb::fastMarching(*inside, seeds, {}, interrupter);
        } catch (const std::invalid_argument&) {
            break; // the tree touches no voxel inside
        }
        Vec3d far;
        double farthest = -1;
        for (auto it = distance->cbeginValueOn(); it; ++it) {
            if (!std::isfinite(*it) || *it <= farthest) continue;
            const Vec3d p = distance->indexToWorld(it.getCoord());
            bool clear = true; // of every tree node's two radii
            for (std::size_t n = 0; n < treeRadius.size() && clear; ++n)
                clear = (p - tree.points()[n]).lengthSqr() > 4 * treeRadius[n] * treeRadius[n];
            if (clear) farthest = *it, far = p;
        }
        if (farthest < 0) break;
        vdb::FastMarchingSettings fm;
        fm.stopPoints = {far};
        const openvdb::FloatGrid::Ptr time = vdb::fastMarching(speed, seeds, fm, interrupter);
        const auto path = pathToTree(*time, far, tree, options.voxel);
        if (!path) break;
        const std::size_t oldNodes = tree.points().size();
        tree.addJoin(tree.add(far), *path, oldNodes);
    }
    return added;
}

} // namespace

JmaptSkeleton jmaptSkeleton(const io::Mesh& mesh, const JmaptSkeletonOptions& options,
                            openvdb::util::NullInterrupter* interrupter) {
    if (mesh.triangles.empty()) throw std::invalid_argument("jmapt skeleton: the mesh has no triangles");
    const vdb::TriangleSoup soup = vdb::toSoup(mesh);
    if (const std::size_t open = vdb::countBoundaryEdges(soup.triangles); open > 0)
        throw std::invalid_argument("jmapt skeleton: the mesh is not closed (" + std::to_string(open) +
                                    " boundary edges): its branches are sought inside it");
    vdb::AreaProjectionSettings settings;
    settings.voxelSize = options.voxel;
    const auto mapt = vdb::multiscaleAreaProjection<openvdb::FloatGrid>(
        vdb::sampleTriangleMesh(mesh, options.voxel / 2), radiiOf(options), settings, true, interrupter);
    const std::vector<openvdb::FloatGrid::ConstPtr> scales(mapt.scales.begin(), mapt.scales.end());
    const vdb::Vesselness<openvdb::FloatGrid> tubes = vdb::multiscaleVesselness(scales, {}, interrupter);
    TubeRadius radius(mapt);
    // A tube is longer than its radius: shorter lines lie across a tube where its shape changes
    // (a capsule's caps give lines 4 cm long across its 10 cm wide ends), not along one.
    std::vector<lines::Centerline> lines =
        lines::extractCenterlines(*tubes.vesselness, *tubes.direction, options.lines, interrupter);
    lines.erase(std::remove_if(lines.begin(), lines.end(),
                               [&](const lines::Centerline& l) { return l.length() < radius.median(l.points); }),
                lines.end());
    if (lines.empty())
        throw std::invalid_argument(
            "jmapt skeleton: no tubular part found (no centerline longer than its tube's radius)");

    JmaptSkeleton out;
    out.lines = lines.size();
    const openvdb::FloatGrid::Ptr speed = vdb::symmetrySpeed(*mapt.jmapt, options.speedFloor);
    Tree tree;
    tree.addLine(lines[0].points); // the longest
    std::size_t joined = 1;
    std::vector<bool> done(lines.size(), false);
    done[0] = true;
    while (std::find(done.begin(), done.end(), false) != done.end()) {
        vdb::FastMarchingSeeds seeds;
        seeds.points = tree.points();
        vdb::FastMarchingSettings fm;
        for (std::size_t l = 0; l < lines.size(); ++l)
            if (!done[l]) fm.stopPoints.insert(fm.stopPoints.end(), lines[l].points.begin(), lines[l].points.end());
        const openvdb::FloatGrid::Ptr time = vdb::fastMarching(*speed, seeds, fm, interrupter);
        auto acc = time->getConstAccessor();
        std::size_t line = 0, at = 0;
        float earliest = std::numeric_limits<float>::infinity();
        for (std::size_t l = 0; l < lines.size(); ++l)
            for (std::size_t i = 0; !done[l] && i < lines[l].points.size(); ++i)
                if (const float t = acc.getValue(time->transform().worldToIndexCellCentered(lines[l].points[i]));
                    t < earliest)
                    earliest = t, line = l, at = i;
        if (!std::isfinite(earliest)) break; // the rest lies outside the front's reach
        done[line] = true;
        const auto path = pathToTree(*time, lines[line].points[at], tree, options.voxel);
        if (!path) continue; // the descent stalled: the line stays out
        const std::size_t oldNodes = tree.points().size();
        tree.addJoin(tree.addLine(lines[line].points)[at], *path, oldNodes);
        ++joined;
    }
    out.leftOut = lines.size() - joined;
    out.branches = addBranches(tree, soup, *speed, radius, options, interrupter);
    std::vector<float>& radii = tree.graph().nodeScalars["radius"];
    for (const Vec3d& p : tree.points()) radii.push_back(float(radius.at(p)));
    out.graph = std::move(tree.graph());
    return out;
}

} // namespace soma::segment
