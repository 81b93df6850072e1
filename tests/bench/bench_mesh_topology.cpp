// The measured choice between OpenMesh, CGAL and our arrays on a 400k-vertex scan (the
// built-in body at a 2.4 mm voxel, exported with 20 holes of 1-30 cm): topology queries (edge
// counts, boundary loops, components, one-rings) and decimation to 50k vertices (OpenMesh's
// quadric Decimater against CGAL's edge collapse with Garland-Heckbert costs, both keeping the
// holes' outlines), with the two-sided surface distance of each result to its input.
// docs/geometry_libraries.md quotes it. Run the Release build:
//   build/release/tests/bench/bench_mesh_topology
#include "geometry/half_edge_mesh.h"
#include "geometry/mesh_geometry.h"
#include "geometry/mesh_topology.h"
#include "geometry/surface_distance.h"
#include "hw/scanner/scan_export.h"
#include "hw/subjects/body.h"
#include "io/mesh_io.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Constrained_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>

namespace fs = std::filesystem;
using namespace soma;

namespace {

constexpr std::size_t kTarget = 50000;

const io::Mesh& scan() {
    static io::Mesh mesh = [] {
        const fs::path file = fs::temp_directory_path() / "soma-bench-topology-scan.ply";
        if (fs::exists(file)) return io::readMesh(file.string(), {});
        hw::Subject s = hw::makeBodySubject(hw::bodyPreset("female-average"), hw::posePreset("standard"), {0.0024});
        hw::ExportDefects d;
        d.holes = 20, d.holeRadiusMin = 0.005, d.holeRadiusMax = 0.15;
        io::Mesh m = hw::exportScan(s.mesh, d, 7).mesh;
        io::writeMesh(file.string(), m);
        return m;
    }();
    return mesh;
}

// --- topology: today's arrays against the half-edge facility ---

void BM_Arrays_EdgeCountsAndLoops(benchmark::State& state) {
    for (auto _ : state) {
        geometry::EdgeUses uses = geometry::countEdgeUses(scan().triangles);
        benchmark::DoNotOptimize(geometry::countOpenEdges(uses));
        benchmark::DoNotOptimize(geometry::countBoundaryLoops(uses));
    }
}
void BM_Arrays_Components(benchmark::State& state) {
    std::uint32_t n = 0;
    for (auto _ : state) benchmark::DoNotOptimize(geometry::vertexComponents(scan(), &n));
}
void BM_OpenMesh_Build(benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(geometry::HalfEdgeMesh(scan()).triangleCount());
}
void BM_OpenMesh_BuildAndLoopsWithSizes(benchmark::State& state) {
    std::size_t loops = 0;
    for (auto _ : state) loops = geometry::HalfEdgeMesh(scan()).boundaryLoops().size();
    state.counters["loops"] = double(loops);
}
void BM_OpenMesh_LoopsWithSizes(benchmark::State& state) {
    geometry::HalfEdgeMesh he(scan());
    for (auto _ : state) benchmark::DoNotOptimize(he.boundaryLoops());
}
// The one-rings of every vertex: compressed rows built from the triangle list (what segment.body
// builds for its geodesic competition) against OpenMesh's circulators on a built mesh.
void BM_Arrays_AllOneRings(benchmark::State& state) {
    for (auto _ : state) {
        const geometry::VertexAdjacency adj = geometry::vertexAdjacency(scan());
        std::uint64_t sum = 0;
        for (std::uint32_t n : adj.next) sum += n;
        benchmark::DoNotOptimize(sum);
    }
}
void BM_OpenMesh_AllOneRings(benchmark::State& state) {
    geometry::HalfEdgeMesh he(scan());
    for (auto _ : state) {
        std::uint64_t sum = 0;
        for (std::uint32_t v = 0; v < he.vertexCount(); ++v)
            for (std::uint32_t n : he.oneRing(v)) sum += n;
        benchmark::DoNotOptimize(sum);
    }
}

// --- decimation to 50k vertices ---

struct Distances {
    double mean = 0, p95 = 0, max = 0;
};

Distances summarize(std::vector<double> d) {
    Distances s;
    if (d.empty()) return s;
    s.mean = std::accumulate(d.begin(), d.end(), 0.0) / double(d.size());
    std::sort(d.begin(), d.end());
    s.p95 = d[std::min(d.size() - 1, std::size_t(0.95 * double(d.size())))];
    s.max = d.back();
    return s;
}

/// Two-sided: the input's vertices to the output's surface, and points spread on the output's
/// triangles (centroid and three interior points each) to the input's surface.
void reportDistance(benchmark::State& state, const io::Mesh& out) {
    const io::Mesh& in = scan();
    // Many candidate vertices: a decimated triangle is far larger than the input's spacing.
    Distances toOut = summarize(geometry::SurfaceDistance(out, 64).distances(in.positions));
    std::vector<io::Vec3f> samples;
    for (const io::Triangle& t : out.triangles)
        for (const auto& w : {std::array<float, 3>{1 / 3.f, 1 / 3.f, 1 / 3.f},
                              {0.6f, 0.2f, 0.2f},
                              {0.2f, 0.6f, 0.2f},
                              {0.2f, 0.2f, 0.6f}}) {
            io::Vec3f p{};
            for (int k = 0; k < 3; ++k)
                p[k] = w[0] * out.positions[t[0]][k] + w[1] * out.positions[t[1]][k] + w[2] * out.positions[t[2]][k];
            samples.push_back(p);
        }
    Distances toIn = summarize(geometry::SurfaceDistance(in).distances(samples));
    state.counters["vertices_out"] = double(out.vertexCount());
    state.counters["in_to_out_mean_mm"] = toOut.mean * 1e3, state.counters["in_to_out_p95_mm"] = toOut.p95 * 1e3;
    state.counters["in_to_out_max_mm"] = toOut.max * 1e3;
    state.counters["out_to_in_mean_mm"] = toIn.mean * 1e3, state.counters["out_to_in_p95_mm"] = toIn.p95 * 1e3;
    state.counters["out_to_in_max_mm"] = toIn.max * 1e3;
    geometry::OpenEdges open = geometry::countOpenEdges(geometry::countEdgeUses(out.triangles));
    state.counters["boundary_edges_out"] = double(open.boundary),
    state.counters["non_manifold_out"] = double(open.nonManifold);
}

// state.range(0): OpenMesh's normal-deviation bound in degrees (0: none); range(1): 1 for the
// multiple-choice decimater (8 random candidates per collapse), 0 for the priority queue;
// range(2): the aspect-ratio bound (0: none).
void BM_OpenMesh_Decimate(benchmark::State& state) {
    geometry::DecimateOptions o;
    o.targetVertices = kTarget;
    o.maxNormalDeviation = double(state.range(0));
    o.multipleChoice = state.range(1) == 1;
    o.maxAspectRatio = double(state.range(2));
    io::Mesh out;
    for (auto _ : state) out = geometry::decimate(scan(), o);
    reportDistance(state, out);
}

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace SMS = CGAL::Surface_mesh_simplification;

/// Border edges are constrained (never collapsed, their vertices fixed): the holes keep their
/// outlines, as DecimateOptions::keepBoundary does with OpenMesh.
struct BorderIsConstrained {
    using key_type = SurfaceMesh::Edge_index;
    using value_type = bool;
    using reference = bool;
    using category = boost::readable_property_map_tag;
    const SurfaceMesh* mesh;
    friend bool get(const BorderIsConstrained& m, key_type e) { return m.mesh->is_border(e); }
};

void BM_CGAL_EdgeCollapseGarlandHeckbert(benchmark::State& state) {
    io::Mesh out;
    for (auto _ : state) {
        const io::Mesh& in = scan();
        SurfaceMesh sm;
        for (const auto& p : in.positions) sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));
        for (const auto& t : in.triangles)
            sm.add_face(SurfaceMesh::Vertex_index(t[0]), SurfaceMesh::Vertex_index(t[1]),
                        SurfaceMesh::Vertex_index(t[2]));
        // Count_stop_predicate counts edges: a surface of V vertices and few holes has about 3V.
        SMS::Count_stop_predicate<SurfaceMesh> stop(3 * kTarget);
        SMS::GarlandHeckbert_plane_policies<SurfaceMesh, Kernel> policies(sm);
        BorderIsConstrained constrained{&sm};
        SMS::Constrained_placement<std::decay_t<decltype(policies.get_placement())>, BorderIsConstrained> placement(
            constrained, policies.get_placement());
        SMS::edge_collapse(sm, stop,
                           CGAL::parameters::get_cost(policies.get_cost())
                               .get_placement(placement)
                               .edge_is_constrained_map(constrained));
        sm.collect_garbage();
        out = io::Mesh{};
        for (auto v : sm.vertices()) {
            const auto& p = sm.point(v);
            out.positions.push_back({float(p.x()), float(p.y()), float(p.z())});
        }
        for (auto f : sm.faces()) {
            io::Triangle t;
            int i = 0;
            for (auto v : sm.vertices_around_face(sm.halfedge(f))) t[i++] = std::uint32_t(v);
            out.triangles.push_back(t);
        }
    }
    reportDistance(state, out);
}

BENCHMARK(BM_Arrays_EdgeCountsAndLoops)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1);
BENCHMARK(BM_Arrays_Components)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1);
BENCHMARK(BM_OpenMesh_Build)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1);
BENCHMARK(BM_OpenMesh_BuildAndLoopsWithSizes)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1);
BENCHMARK(BM_OpenMesh_LoopsWithSizes)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1);
BENCHMARK(BM_Arrays_AllOneRings)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1);
BENCHMARK(BM_OpenMesh_AllOneRings)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1);
BENCHMARK(BM_OpenMesh_Decimate)
    ->Args({0, 0, 0})
    ->Args({30, 0, 0})
    ->Args({0, 1, 0})
    ->Args({30, 1, 0})
    ->Args({45, 1, 0})
    ->Args({0, 1, 10})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_CGAL_EdgeCollapseGarlandHeckbert)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

/// Collects real times so main can print each as a ratio to the arrays' edge count.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs)
            seconds[r.benchmark_name()] = r.GetAdjustedRealTime() * (r.time_unit == benchmark::kSecond ? 1 : 1e-3);
        ConsoleReporter::ReportRuns(runs);
    }
    std::map<std::string, double> seconds;
};

} // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    std::printf("scan: %zu vertices, %zu triangles\n", scan().vertexCount(), scan().triangleCount());
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    const auto base = reporter.seconds.find("BM_Arrays_EdgeCountsAndLoops/min_time:1.000/real_time");
    if (base != reporter.seconds.end())
        for (const auto& [name, s] : reporter.seconds)
            std::printf("%-70s %8.2fx the arrays' edge count\n", name.c_str(), s / base->second);
    benchmark::Shutdown();
}
