// The hole sizes of body scans, measured for remesh.vdb's default hole_size:
// every boundary loop's span (the largest distance across it, geometry::HalfEdgeMesh) after
// clean.scan, on (1) the virtual scanner's scans of the built-in body (5 presets x 3 postures,
// its own occlusion holes: armpits, crotch, soles, crown) and (2) scanner-software exports of
// SCAPE's poses (hw::exportScan: 8 holes of 1-30 cm, 4 patches; skipped without the real data).
// Then, per scan, the smallest hole_size (of 5-35 cm) at which remesh.vdb's closing closes it,
// and remesh.vdb at its defaults against the scan's truth (the subject's or SCAPE's mesh).
// A plain program (minutes; not in ctest); docs/geometry_libraries.md quotes its table.
//   build/release/tests/bench/hole_sizes [SCAPE_MESHES_DIR]
#include "geometry/half_edge_mesh.h"
#include "hw/scanner/scan_export.h"
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "io/mesh_io.h"
#include "nodes/clean/scan_cleaning.h"
#include "nodes/remesh/level_set_remesh.h"
#include "nodes/remesh/remesh_common.h"
#include "nodes/remesh/surface_quality.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace soma;

namespace {

/// The smallest of the candidate hole sizes (m) at which remesh.vdb's closing closes `cleaned`
/// (0 when none does).
double smallestClosingSize(const io::Mesh& cleaned) {
    for (double size : {0.05, 0.07, 0.09, 0.11, 0.13, 0.15, 0.20, 0.25, 0.30, 0.35}) {
        remesh::ClosingOptions o;
        o.holeSize = size;
        try {
            remesh::closeByLevelSet(cleaned, o);
            return size;
        } catch (const std::runtime_error&) { // RemeshError: "a hole wider than hole_size stays open"
        }
    }
    return 0;
}

struct ScanHoles {
    std::vector<double> spans; ///< m, of the cleaned scan's loops, largest first
    double closing = 0;        ///< m: smallestClosingSize
    std::string remesh;        ///< remesh.vdb at its defaults against the truth, or its error
};

/// "watertight | skin mean | surface mean | p95 | volume error" of remesh.vdb at its defaults.
std::string remeshAgainstTruth(const io::Mesh& cleaned, const io::Mesh& truth) {
    try {
        const remesh::SurfaceAccuracy a =
            remesh::compareToTruth(remesh::remeshVdb(cleaned, remesh::VdbRemeshOptions{}).mesh, truth);
        char text[160];
        std::snprintf(text, sizeof text, "%s | %.2f | %.2f | %.2f | %+.2f%%",
                      a.boundaryEdges == 0 && a.nonManifoldEdges == 0 ? "yes" : "no", a.measuredToTruth.mean * 1e3,
                      a.resultToTruth.mean * 1e3, a.resultToTruth.p95 * 1e3, a.volumeErrorPercent);
        return text;
    } catch (const std::runtime_error& e) {
        return std::string("fails: ") + e.what();
    }
}

ScanHoles holesOf(const io::Mesh& scan, const io::Mesh& truth) {
    const clean::CleanResult cleaned = clean::cleanScan(scan, clean::CleanOptions{});
    ScanHoles h;
    h.closing = smallestClosingSize(cleaned.mesh);
    h.remesh = remeshAgainstTruth(cleaned.mesh, truth);
    for (const geometry::BoundaryLoop& loop : geometry::HalfEdgeMesh(cleaned.mesh).boundaryLoops())
        h.spans.push_back(loop.span);
    std::sort(h.spans.rbegin(), h.spans.rend());
    return h;
}

double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
}

/// One row per source: loops per scan, spans' median / 90th / 99th percentile, the largest
/// loop of each scan (median and worst over the scans), and the smallest hole_size that closes
/// (median and worst), in mm.
void row(const char* source, const std::vector<ScanHoles>& scans) {
    std::vector<double> all, largest, closing;
    for (const ScanHoles& s : scans) {
        all.insert(all.end(), s.spans.begin(), s.spans.end());
        largest.push_back(s.spans.empty() ? 0 : s.spans.front());
        closing.push_back(s.closing);
    }
    std::printf("| %s | %zu | %.1f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f |\n", source, scans.size(),
                double(all.size()) / double(scans.size()), quantile(all, 0.5) * 1e3, quantile(all, 0.9) * 1e3,
                quantile(all, 0.99) * 1e3, quantile(largest, 0.5) * 1e3,
                *std::max_element(largest.begin(), largest.end()) * 1e3, quantile(closing, 0.5) * 1e3,
                *std::max_element(closing.begin(), closing.end()) * 1e3);
}

} // namespace

int main(int argc, char** argv) {
    std::printf("| source | scans | loops per scan | span p50 (mm) | p90 | p99 | largest per scan, median | worst | "
                "hole_size that closes, median (mm) | worst |\n|---|---|---|---|---|---|---|---|---|---|\n");
    std::vector<ScanHoles> virtualScans;
    std::vector<std::string> remeshRows;
    auto printRemeshRows = [&] {
        std::printf(
            "\nremesh.vdb at its defaults against the truth (mm):\n\n| scan | watertight | skin mean | surface mean | "
            "surface p95 | volume error |\n|---|---|---|---|---|---|\n");
        for (const std::string& r : remeshRows) std::printf("%s\n", r.c_str());
    };
    for (const char* preset : {"female-average", "male-average", "female-obese", "male-obese", "female-thin"})
        for (const char* pose : {"standard", "arms-relaxed", "legs-apart"}) {
            hw::Subject s = hw::makeBodySubject(hw::bodyPreset(preset), hw::posePreset(pose));
            const ScanHoles& h =
                virtualScans.emplace_back(holesOf(hw::scanSubject(s, hw::ScannerParameters{}, 1).mesh, s.mesh));
            std::fprintf(stderr, "%s %s: %zu loops, largest %.0f mm, closes at %.0f mm\n", preset, pose, h.spans.size(),
                         h.spans.empty() ? 0 : h.spans.front() * 1e3, h.closing * 1e3);
            remeshRows.push_back(std::string("| ") + preset + " " + pose + " | " + h.remesh + " |");
        }
    row("virtual scanner, built-in body", virtualScans);

    fs::path scape =
        argc > 1 ? fs::path(argv[1])
                 : fs::path(std::getenv("HOME") ? std::getenv("HOME") : "") / ".cache/somagraph/real/scape/meshes";
    if (!fs::is_directory(scape)) {
        std::printf("(SCAPE not found at %s: its row is skipped)\n", scape.c_str());
        printRemeshRows();
        return 0;
    }
    std::vector<ScanHoles> exports;
    for (int k = 0; k < 70; k += 10) {
        char name[32];
        std::snprintf(name, sizeof name, "mesh%03d.off", k);
        if (!fs::exists(scape / name)) continue;
        io::ReadOptions read;
        read.units = io::LengthUnit::Metre, read.up = io::UpAxis::Auto;
        hw::ExportDefects d;
        d.holes = 8, d.patches = 4, d.flippedShare = 0.3;
        const io::Mesh source = io::readMesh((scape / name).string(), read);
        exports.push_back(holesOf(hw::exportScan(source, d, std::uint64_t(k + 1)).mesh, source));
        remeshRows.push_back(std::string("| SCAPE export ") + name + " | " + exports.back().remesh + " |");
    }
    row("SCAPE exports (8 holes of 1-30 cm, 4 patches)", exports);
    printRemeshRows();
}
