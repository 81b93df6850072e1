// The built-in body as an OpenVDB narrow-band level set and a watertight labelled mesh.
// The implicit function is sampled only in leaves near the surface (a coarse pass on leaf
// centres culls the rest), then signs are flood-filled: no dense grid is ever allocated.
#include "hw/subjects/body.h"
#include "geometry/hull2d.h"
#include "geometry/vec3.h"

#include "vdb/mesh_volume.h"

#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace soma::hw {

namespace {

using LeafT = openvdb::FloatTree::LeafNodeType;
constexpr int kLeafDim = LeafT::DIM; // 8

openvdb::FloatGrid::Ptr sampleLevelSet(const BodyShape& body, double voxel, double halfWidth) {
    const float background = static_cast<float>(halfWidth * voxel);
    auto grid = openvdb::FloatGrid::create(background);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    grid->setName("body");

    openvdb::BBoxd box = body.bounds(2 * halfWidth * voxel);
    openvdb::Coord lo = openvdb::Coord::floor(box.min() / voxel), hi = openvdb::Coord::ceil(box.max() / voxel);
    std::vector<openvdb::Coord> candidates;
    // Leaf centres farther from the surface than the leaf's half diagonal (with slack for the
    // distance being an estimate) plus the band cannot hold a band voxel.
    const double halfDiagonal = 0.5 * std::sqrt(3.0) * kLeafDim * voxel;
    for (int x = lo.x() & ~(kLeafDim - 1); x <= hi.x(); x += kLeafDim)
        for (int y = lo.y() & ~(kLeafDim - 1); y <= hi.y(); y += kLeafDim)
            for (int z = lo.z() & ~(kLeafDim - 1); z <= hi.z(); z += kLeafDim) candidates.emplace_back(x, y, z);
    std::vector<char> keep(candidates.size(), 0);
    tbb::parallel_for(std::size_t(0), candidates.size(), [&](std::size_t i) {
        openvdb::Vec3d centre = (candidates[i].asVec3d() + openvdb::Vec3d(0.5 * (kLeafDim - 1))) * voxel;
        keep[i] = std::abs(body.distance(centre)) < 1.5 * halfDiagonal + background;
    });
    std::vector<openvdb::Coord> leaves;
    for (std::size_t i = 0; i < candidates.size(); ++i)
        if (keep[i]) leaves.push_back(candidates[i]);

    // Within a kept leaf, 4^3 sub-blocks far from the surface get the clamped value of their centre.
    std::vector<std::array<float, LeafT::SIZE>> values(leaves.size());
    const double subHalfDiagonal = 0.5 * halfDiagonal;
    tbb::parallel_for(std::size_t(0), leaves.size(), [&](std::size_t i) {
        for (int sub = 0; sub < 8; ++sub) {
            openvdb::Coord o = leaves[i] + openvdb::Coord((sub & 1) * 4, ((sub >> 1) & 1) * 4, ((sub >> 2) & 1) * 4);
            double centre = body.distance((o.asVec3d() + openvdb::Vec3d(1.5)) * voxel);
            bool far = std::abs(centre) >= 1.5 * subHalfDiagonal + background;
            for (int x = 0; x < 4; ++x)
                for (int y = 0; y < 4; ++y)
                    for (int z = 0; z < 4; ++z) {
                        openvdb::Coord ijk = o + openvdb::Coord(x, y, z);
                        float v = far ? (centre < 0 ? -background : background)
                                      : static_cast<float>(body.distance(ijk.asVec3d() * voxel));
                        values[i][LeafT::coordToOffset(ijk)] = v;
                    }
        }
    });
    auto& tree = grid->tree();
    for (std::size_t i = 0; i < leaves.size(); ++i) {
        const auto& v = values[i];
        if (std::none_of(v.begin(), v.end(), [&](float d) { return std::abs(d) < background; })) continue;
        LeafT* leaf = tree.touchLeaf(leaves[i]);
        for (openvdb::Index n = 0; n < LeafT::SIZE; ++n) {
            if (std::abs(v[n]) < background)
                leaf->setValueOn(n, v[n]);
            else
                leaf->setValueOff(n, v[n] < 0 ? -background : background);
        }
    }
    openvdb::tools::signedFloodFill(tree);
    return grid;
}

io::Mesh meshOf(const openvdb::FloatGrid& grid, const BodyShape& body, double voxel) {
    vdb::TriangleSoup soup = vdb::signedDistanceToMesh(grid, 0.0, 0.0);
    io::Mesh mesh;
    mesh.positions.reserve(soup.points.size());
    for (const openvdb::Vec3s& p : soup.points) mesh.positions.push_back(geometry::toVec3f(p));
    for (const openvdb::Vec3I& t : soup.triangles) mesh.triangles.push_back({t[0], t[1], t[2]});
    mesh.labels.resize(mesh.positions.size());
    mesh.normals.resize(mesh.positions.size());
    // Normals from the level set's gradient: cheaper than the implicit function, same surface.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.positions.size()),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        openvdb::FloatGrid::ConstAccessor accessor = grid.getConstAccessor(); // the sampler keeps a reference
        openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampler(
            accessor, grid.transform());
        const double h = 0.5 * voxel;
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            openvdb::Vec3d p = geometry::toVec3d(mesh.positions[i]);
            mesh.labels[i] = static_cast<std::int32_t>(body.part(p));
            openvdb::Vec3d g(
                sampler.wsSample(p + openvdb::Vec3d(h, 0, 0)) - sampler.wsSample(p - openvdb::Vec3d(h, 0, 0)),
                sampler.wsSample(p + openvdb::Vec3d(0, h, 0)) - sampler.wsSample(p - openvdb::Vec3d(0, h, 0)),
                sampler.wsSample(p + openvdb::Vec3d(0, 0, h)) - sampler.wsSample(p - openvdb::Vec3d(0, 0, h)));
            g.normalize();
            mesh.normals[i] = geometry::toVec3f(g);
        }
    });
    return mesh;
}

void measure(Subject& s, const BodyShape& body) {
    double top = 0;
    for (const io::Vec3f& p : s.mesh.positions) top = std::max(top, static_cast<double>(p[2]));
    s.stature = top;
    s.measurements["stature"] = top;
    const std::vector<BodyPart> armFree = {BodyPart::Head, BodyPart::Trunk, BodyPart::LegLeft, BodyPart::LegRight};
    std::map<std::string, double> levels = body.levels();
    for (const char* name : {"chest", "waist", "hip"}) {
        s.measurements[std::string(name) + "_height"] = levels[name];
        s.measurements[std::string(name) + "_girth"] = sectionGirth(s.mesh, levels[name], armFree);
    }
    s.measurements["thigh_height"] = levels["thigh"];
    s.measurements["thigh_girth"] = sectionGirth(s.mesh, levels["thigh"], {BodyPart::LegLeft});
    s.measurements["calf_height"] = levels["calf"];
    s.measurements["calf_girth"] = sectionGirth(s.mesh, levels["calf"], {BodyPart::LegLeft});
    s.measurements["neck_height"] = levels["neck"];
    s.measurements["neck_girth"] = sectionGirth(s.mesh, levels["neck"], {BodyPart::Head});
    const Landmark* l = s.landmark("acromion_l");
    const Landmark* r = s.landmark("acromion_r");
    if (l && r) s.measurements["biacromial_breadth"] = (l->position - r->position).length();
    if (const Landmark* c = s.landmark("crotch")) s.measurements["crotch_height"] = c->position[2];
}

} // namespace

Subject makeBodySubject(const BodyParameters& parameters, const Pose& pose, const BodyMeshOptions& options) {
    if (!(options.voxel >= 5e-4 && options.voxel <= 0.05))
        throw std::invalid_argument("body voxel must be within 0.5-50 mm");
    auto t0 = std::chrono::steady_clock::now();
    auto lap = [&](const char* what) {
        if (!std::getenv("SOMA_BODY_DEBUG")) return;
        auto t1 = std::chrono::steady_clock::now();
        std::fprintf(stderr, "%s %.3f s\n", what, std::chrono::duration<double>(t1 - t0).count());
        t0 = t1;
    };
    BodyShape body(parameters, pose);
    lap("shape");
    Subject s;
    s.name = std::string("builtin ") + (parameters.sex == Sex::Female ? "female" : "male") + " " + pose.name;
    s.levelSet = sampleLevelSet(body, options.voxel, options.halfWidth);
    lap("level set");
    s.mesh = meshOf(*s.levelSet, body, options.voxel);
    lap("mesh");
    s.landmarks = body.landmarks();
    measure(s, body);
    lap("landmarks, measurements");
    return s;
}

double sectionGirth(const io::Mesh& mesh, double height, const std::vector<BodyPart>& parts) {
    auto wanted = [&](std::uint32_t v) {
        if (parts.empty()) return true;
        if (mesh.labels.empty()) return false;
        return std::find(parts.begin(), parts.end(), static_cast<BodyPart>(mesh.labels[v])) != parts.end();
    };
    std::vector<std::array<double, 2>> points;
    for (const io::Triangle& t : mesh.triangles)
        for (int e = 0; e < 3; ++e) {
            std::uint32_t a = t[e], b = t[(e + 1) % 3];
            if (a > b) continue; // each shared edge once (the other triangle has it reversed)
            const io::Vec3f &pa = mesh.positions[a], &pb = mesh.positions[b];
            if ((pa[2] >= height) == (pb[2] >= height) || !wanted(a) || !wanted(b)) continue;
            double s = (height - pa[2]) / (static_cast<double>(pb[2]) - pa[2]);
            points.push_back({pa[0] + s * (pb[0] - pa[0]), pa[1] + s * (pb[1] - pa[1])});
        }
    return geometry::convexHullPerimeter(points);
}

openvdb::FloatGrid::ConstPtr subjectLevelSet(Subject& subject, double voxel) {
    if (subject.levelSet) return subject.levelSet;
    subject.levelSet = vdb::meshToSignedDistance(vdb::toSoup(subject.mesh), voxel, 3.0);
    subject.levelSet->setGridClass(openvdb::GRID_LEVEL_SET);
    return subject.levelSet;
}

} // namespace soma::hw
