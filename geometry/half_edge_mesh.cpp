// The only unit that includes OpenMesh (its templates are instantiated once, here).
#include "geometry/half_edge_mesh.h"

#include "geometry/mesh_geometry.h"
#include "geometry/mesh_topology.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/McDecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soma::geometry {

namespace {

struct Traits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d; // doubles: scan coordinates in metres with 0.1 mm detail
    using Normal = OpenMesh::Vec3d;
    VertexAttributes(OpenMesh::Attributes::Status);
    EdgeAttributes(OpenMesh::Attributes::Status);
    HalfedgeAttributes(OpenMesh::Attributes::Status);
    FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;
using VH = TriMesh::VertexHandle;

double distance(const TriMesh& m, VH a, VH b) { return (m.point(a) - m.point(b)).norm(); }

/// The largest distance between two of the loop's vertices (BoundaryLoop::span).
double loopSpan(const TriMesh& m, const std::vector<VH>& loop) {
    constexpr std::size_t kExact = 2048;
    std::vector<VH> sample;
    if (loop.size() <= kExact)
        sample = loop;
    else
        for (std::size_t i = 0; i < kExact; ++i) sample.push_back(loop[i * loop.size() / kExact]);
    double best = 0;
    for (std::size_t i = 0; i < sample.size(); ++i)
        for (std::size_t j = i + 1; j < sample.size(); ++j)
            best = std::max(best, (m.point(sample[i]) - m.point(sample[j])).sqrnorm());
    return std::sqrt(best);
}

/// Adds the modules of `options` to `decimater` and collapses to the target.
template <class Decimater>
void runDecimater(Decimater& decimater, const DecimateOptions& options) {
    typename OpenMesh::Decimater::ModQuadricT<TriMesh>::Handle quadric;
    decimater.add(quadric);
    // ModQuadricT's error is the squared distance to the original planes (m^2).
    if (options.maxError > 0)
        decimater.module(quadric).set_max_err(options.maxError * options.maxError, false);
    else
        decimater.module(quadric).unset_max_err();
    typename OpenMesh::Decimater::ModNormalFlippingT<TriMesh>::Handle normals;
    if (options.maxNormalDeviation > 0) {
        decimater.add(normals);
        decimater.module(normals).set_max_normal_deviation(float(options.maxNormalDeviation));
    }
    typename OpenMesh::Decimater::ModAspectRatioT<TriMesh>::Handle aspect;
    if (options.maxAspectRatio > 0) {
        decimater.add(aspect);
        decimater.module(aspect).set_aspect_ratio(float(options.maxAspectRatio)); // longest edge / its height
    }
    if (!decimater.initialize()) throw std::logic_error("decimate: OpenMesh Decimater did not initialize");
    decimater.decimate_to(options.targetVertices);
}

} // namespace

struct HalfEdgeMesh::Impl {
    TriMesh mesh;
    std::vector<std::uint32_t> refused, degenerate;
    /// Edge uses of the input's triangles, kept only when some were refused: a loop around a
    /// refused triangle is no hole of the input (boundaryLoops leaves it out).
    EdgeUses inputUses;

    explicit Impl(const io::Mesh& in) {
        mesh.reserve(in.vertexCount(), in.triangleCount() * 3 / 2, in.triangleCount());
        for (const io::Vec3f& p : in.positions) mesh.add_vertex(TriMesh::Point(p[0], p[1], p[2]));
        for (std::uint32_t t = 0; t < in.triangleCount(); ++t) {
            const io::Triangle& tri = in.triangles[t];
            for (std::uint32_t v : tri)
                if (v >= in.vertexCount())
                    throw std::invalid_argument("triangle " + std::to_string(t) + " uses vertex " + std::to_string(v) +
                                                " of " + std::to_string(in.vertexCount()));
            if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
                degenerate.push_back(t);
                continue;
            }
            const VH v[3] = {VH(int(tri[0])), VH(int(tri[1])), VH(int(tri[2]))};
            // add_face's own refusals print to OpenMesh's error stream; the same conditions are
            // tested first so that a scan's thousand non-manifold triangles are listed, not printed.
            if (!canAdd(v) || !mesh.add_face(v[0], v[1], v[2]).is_valid()) refused.push_back(t);
        }
        if (!refused.empty()) inputUses = countEdgeUses(in.triangles);
    }

    /// Whether h's edge is a boundary edge of the input too (always, when nothing was refused).
    bool inputBoundary(TriMesh::HalfedgeHandle h) const {
        if (refused.empty()) return true;
        auto it = inputUses.find(
            edgeKey(std::uint32_t(mesh.from_vertex_handle(h).idx()), std::uint32_t(mesh.to_vertex_handle(h).idx())));
        return it != inputUses.end() && it->second == 1;
    }

    /// PolyConnectivity::add_face's preconditions: every corner on the boundary (or isolated)
    /// and every edge that exists already free on the new face's side.
    bool canAdd(const VH (&v)[3]) const {
        for (int i = 0; i < 3; ++i) {
            if (!mesh.is_boundary(v[i])) return false;
            TriMesh::HalfedgeHandle h = mesh.find_halfedge(v[i], v[(i + 1) % 3]);
            if (h.is_valid() && !mesh.is_boundary(h)) return false;
        }
        return true;
    }
};

HalfEdgeMesh::HalfEdgeMesh(const io::Mesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}
HalfEdgeMesh::~HalfEdgeMesh() = default;
HalfEdgeMesh::HalfEdgeMesh(HalfEdgeMesh&&) noexcept = default;
HalfEdgeMesh& HalfEdgeMesh::operator=(HalfEdgeMesh&&) noexcept = default;

std::size_t HalfEdgeMesh::vertexCount() const { return impl_->mesh.n_vertices(); }
std::size_t HalfEdgeMesh::triangleCount() const { return impl_->mesh.n_faces(); }
const std::vector<std::uint32_t>& HalfEdgeMesh::refusedTriangles() const { return impl_->refused; }
const std::vector<std::uint32_t>& HalfEdgeMesh::degenerateTriangles() const { return impl_->degenerate; }

std::vector<BoundaryLoop> HalfEdgeMesh::boundaryLoops() const {
    const TriMesh& m = impl_->mesh;
    std::vector<bool> seen(m.n_halfedges(), false);
    std::vector<BoundaryLoop> loops;
    for (TriMesh::HalfedgeHandle start : m.halfedges()) {
        if (seen[start.idx()] || !m.is_boundary(start) || m.is_isolated(m.from_vertex_handle(start))) continue;
        BoundaryLoop loop;
        std::vector<VH> walk;
        bool hole = true;
        for (TriMesh::HalfedgeHandle h = start; !seen[h.idx()]; h = m.next_halfedge_handle(h)) {
            seen[h.idx()] = true;
            walk.push_back(m.from_vertex_handle(h));
            loop.perimeter += distance(m, m.from_vertex_handle(h), m.to_vertex_handle(h));
            hole = hole && impl_->inputBoundary(h);
        }
        if (!hole) continue;
        loop.span = loopSpan(m, walk);
        for (VH v : walk) loop.vertices.push_back(std::uint32_t(v.idx()));
        loops.push_back(std::move(loop));
    }
    std::sort(loops.begin(), loops.end(),
              [](const BoundaryLoop& a, const BoundaryLoop& b) { return a.perimeter > b.perimeter; });
    return loops;
}

std::vector<std::uint32_t> HalfEdgeMesh::oneRing(std::uint32_t v) const {
    const TriMesh& m = impl_->mesh;
    if (v >= m.n_vertices())
        throw std::out_of_range("vertex " + std::to_string(v) + " of " + std::to_string(m.n_vertices()));
    std::vector<std::uint32_t> ring;
    for (VH n : m.vv_range(VH(int(v)))) ring.push_back(std::uint32_t(n.idx()));
    return ring;
}

std::vector<std::uint32_t> HalfEdgeMesh::nonManifoldVertices() const {
    const TriMesh& m = impl_->mesh;
    std::vector<std::uint32_t> out;
    for (VH v : m.vertices())
        if (!m.is_manifold(v)) out.push_back(std::uint32_t(v.idx()));
    return out;
}

io::Mesh decimate(const io::Mesh& input, const DecimateOptions& options) {
    if (options.targetVertices == 0) throw std::invalid_argument("decimate: targetVertices must be at least 1");
    HalfEdgeMesh::Impl built(input);
    TriMesh& m = built.mesh;
    m.update_face_normals();
    if (options.keepBoundary)
        for (VH v : m.vertices())
            if (m.is_boundary(v)) m.status(v).set_locked(true);

    if (options.multipleChoice) {
        OpenMesh::Decimater::McDecimaterT<TriMesh> decimater(m);
        decimater.set_samples(options.samples);
        runDecimater(decimater, options);
    } else {
        OpenMesh::Decimater::DecimaterT<TriMesh> decimater(m);
        runDecimater(decimater, options);
    }

    // Survivors keep their input index (handles are not renumbered before garbage collection), so
    // the input's attributes stay with them; compaction drops the collapsed vertices, which no
    // surviving triangle uses.
    io::Mesh out = input;
    out.triangles.clear();
    for (TriMesh::FaceHandle f : m.faces()) { // skips deleted faces
        io::Triangle t;
        int i = 0;
        for (VH v : m.fv_range(f)) t[i++] = std::uint32_t(v.idx());
        out.triangles.push_back(t);
    }
    return compactMesh(out, std::vector<bool>(out.vertexCount(), true), std::vector<bool>(out.triangleCount(), true),
                       /*dropUnreferenced=*/true);
}

} // namespace soma::geometry
