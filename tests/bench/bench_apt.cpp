// MAPT benchmarks, every speed figure a ratio against a baseline run in the same process.
//
//  1. A ~50k-triangle unit sphere at the thesis's 10 radii, against the floor (projection and
//     splatting only, no kernel sum) and against one thread.
//  2. The body study (BM_Body*): the default virtual scan (acquire.virtual: female-obese,
//     arms-relaxed, seed 7; cleaned by clean.scan as in the pipeline), 28 radii from 2 to 30 cm at
//     5 mm voxels, sphere kernel, inward side. It reports time, peak memory, active voxels per
//     grid, the written .vdb's size and the dense grid of the same extent, against (a) the floor
//     and (b) the brute-force sum of equation (1) on a subset of voxels, extrapolated per voxel,
//     and (c) the same transform with every radius's ball summed directly (no FFT route);
//     and the Gaussian kernel's sparsity per pruning tolerance against the sphere kernel's.
//
//   bench_apt                         everything (the body study takes a few minutes on 2 cores)
//   bench_apt --short                 the body study at 1 cm voxels and 8 radii only (< 1 min)
//   bench_apt --benchmark_filter=Body the body study only
// After the benchmarks the body study prints one line per radius (radius, kernel radius in voxels,
// splat voxels, active voxels, splat and kernel-sum seconds: the automatic choice, then the direct
// and the Fourier route forced).
#include "hw/phantoms.h"
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "geometry/vec3.h"
#include "nodes/clean/scan_cleaning.h"
#include "vdb/area_projection.h"
#include "vdb/grid_io.h"

#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

using namespace soma;

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<openvdb::Vec3s> pointsOf(const io::Mesh& mesh) {
    std::vector<openvdb::Vec3s> points;
    for (const auto& p : mesh.positions) points.push_back(geometry::toVec3s(p));
    return points;
}

std::vector<openvdb::Vec3I> trianglesOf(const io::Mesh& mesh) {
    std::vector<openvdb::Vec3I> tris;
    for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
    return tris;
}

// ---------------------------------------------------------------------------------------------
// 1. The unit sphere at the thesis's defaults.

struct Scene {
    vdb::SurfaceSamples samples;
    std::size_t triangles = 0;
};

/// A unit UV sphere (a capsule of length 0) of about 50k triangles.
const Scene& sphereScene(double spacing) {
    static std::map<double, Scene> scenes;
    auto it = scenes.find(spacing);
    if (it != scenes.end()) return it->second;
    vdb::initialize();
    io::Mesh mesh = hw::capsule(1.0, 0.0, 224);
    Scene sc;
    sc.triangles = mesh.triangles.size();
    sc.samples = vdb::sampleTriangleMesh(pointsOf(mesh), trianglesOf(mesh), spacing);
    return scenes.emplace(spacing, std::move(sc)).first->second;
}

/// Voxel = s / divisor; radii s, 2s, ..., 10s (the thesis's defaults when divisor is 1).
struct Setup {
    const Scene* scene;
    vdb::AreaProjectionSettings settings;
    std::vector<double> radii;
};

Setup sphereSetup(int divisor, vdb::ProjectionKernel kernel = vdb::ProjectionKernel::Sphere) {
    double s = std::sqrt(4 * M_PI / (80 * M_PI)); // of the unit sphere
    Setup su;
    su.settings.voxelSize = s / divisor;
    su.settings.kernel = kernel;
    su.scene = &sphereScene(su.settings.voxelSize / 2);
    su.radii = vdb::thesisRadii(s, 10);
    return su;
}

double floorSeconds(const Setup& su) {
    auto start = std::chrono::steady_clock::now();
    for (double r : su.radii)
        benchmark::DoNotOptimize(vdb::projectArea(su.scene->samples, r, su.settings.voxelSize, su.settings.side));
    return secondsSince(start);
}

void report(benchmark::State& state, const Setup& su, const vdb::MultiscaleAreaProjection<openvdb::FloatGrid>& result,
            double seconds, double floor) {
    std::size_t active = 0;
    for (const auto& g : result.scales) active += g->activeVoxelCount();
    state.counters["triangles"] = double(su.scene->triangles);
    state.counters["samples"] = double(su.scene->samples.size());
    state.counters["active_per_scale"] = double(active) / su.radii.size();
    state.counters["floor_s"] = floor;
    state.counters["x_floor"] = seconds / floor;
}

void BM_Mapt10Radii(benchmark::State& state) {
    Setup su = sphereSetup(int(state.range(0)),
                           state.range(1) ? vdb::ProjectionKernel::Gaussian : vdb::ProjectionKernel::Sphere);
    if (state.range(1) == 2)
        su.settings.sumMethod = vdb::KernelSumMethod::Direct; // the Gaussian's passes only: the baseline of /1
    double floor = floorSeconds(su);
    vdb::MultiscaleAreaProjection<openvdb::FloatGrid> result;
    double seconds = 0;
    for (auto _ : state) {
        auto start = std::chrono::steady_clock::now();
        result = vdb::multiscaleAreaProjection(su.scene->samples, su.radii, su.settings, true);
        seconds = secondsSince(start);
    }
    report(state, su, result, seconds, floor);
}

void BM_Mapt10RadiiOneThread(benchmark::State& state) {
    Setup su = sphereSetup(int(state.range(0)));
    tbb::task_arena one(1);
    double floor = 0;
    one.execute([&] { floor = floorSeconds(su); });
    vdb::MultiscaleAreaProjection<openvdb::FloatGrid> result;
    double seconds = 0;
    for (auto _ : state) {
        auto start = std::chrono::steady_clock::now();
        one.execute([&] { result = vdb::multiscaleAreaProjection(su.scene->samples, su.radii, su.settings, true); });
        seconds = secondsSince(start);
    }
    report(state, su, result, seconds, floor);
}

void BM_SplatOnly10Radii(benchmark::State& state) {
    Setup su = sphereSetup(int(state.range(0)));
    for (auto _ : state)
        for (double r : su.radii)
            benchmark::DoNotOptimize(vdb::projectArea(su.scene->samples, r, su.settings.voxelSize, su.settings.side));
    state.counters["samples"] = double(su.scene->samples.size());
}

// ---------------------------------------------------------------------------------------------
// 2. The body study.

struct BodyStudy {
    double voxel = 0.005; ///< m
    int radiusCount = 28; ///< from 2 to 30 cm, evenly spaced
    int bruteVoxels = 24; ///< voxels per probed radius for the brute-force estimate
    std::vector<double> radii() const {
        std::vector<double> r;
        for (int i = 0; i < radiusCount; ++i) r.push_back(0.02 + (0.30 - 0.02) * i / (radiusCount - 1));
        return r;
    }
};
BodyStudy gStudy;
bool gBodyStudyRan = false; ///< the per-radius table is printed only after BM_BodyMapt

/// The cleaned default virtual scan (the mesh apt.multiscale gets in the pipeline), sampled as
/// apt.multiscale samples it: spacing = voxel / sqrt(density 4).
const Scene& bodyScene(double voxel) {
    static std::map<double, Scene> scenes;
    auto it = scenes.find(voxel);
    if (it != scenes.end()) return it->second;
    vdb::initialize();
    hw::Subject subject = hw::makeBodySubject(hw::bodyPreset("female-obese"), hw::posePreset("arms-relaxed"));
    io::Mesh scan = hw::scanSubject(subject, {}, 7).mesh;
    io::Mesh clean = clean::cleanScan(scan, {}).mesh;
    Scene sc;
    sc.triangles = clean.triangles.size();
    std::fprintf(stderr, "body scan: %zu triangles raw, %zu after cleaning\n", scan.triangles.size(),
                 clean.triangles.size());
    sc.samples = vdb::sampleTriangleMesh(pointsOf(clean), trianglesOf(clean), voxel / 2);
    return scenes.emplace(voxel, std::move(sc)).first->second;
}

vdb::AreaProjectionSettings bodySettings() {
    vdb::AreaProjectionSettings settings;
    settings.voxelSize = gStudy.voxel;
    settings.side = vdb::ProjectionSide::Inward; // the scanner winds its triangles outward
    return settings;
}

/// Resident set size now, in bytes (from /proc/self/statm).
double residentBytes() {
    std::ifstream statm("/proc/self/statm");
    double size = 0, resident = 0;
    statm >> size >> resident;
    return resident * double(sysconf(_SC_PAGESIZE));
}

/// Samples the resident set every millisecond while alive: the peak of a call that allocates
/// and frees (ru_maxrss only gives the process's high-water mark, scene construction included).
class PeakMemory {
public:
    PeakMemory()
        : before_(residentBytes()), peak_(before_), thread_([this] {
              while (!done_) {
                  peak_ = std::max(peak_.load(), residentBytes());
                  std::this_thread::sleep_for(std::chrono::milliseconds(1));
              }
          }) {}
    ~PeakMemory() { stop(); }
    void stop() {
        done_ = true;
        if (thread_.joinable()) thread_.join();
        peak_ = std::max(peak_.load(), residentBytes());
    }
    double before() const { return before_; }
    double peak() const { return peak_; }

private:
    double before_;
    std::atomic<double> peak_;
    std::atomic<bool> done_{false};
    std::thread thread_;
};

/// Equation (1) literally: the area of the samples whose projection falls in the ball of radius
/// sigma around each voxel centre, every sample against every voxel.
std::vector<double> bruteForceApt(const vdb::SurfaceSamples& samples, double radius, double sigma,
                                  const std::vector<openvdb::Vec3d>& centres) {
    std::vector<double> apt(centres.size(), 0.0);
    const double sigma2 = sigma * sigma;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, centres.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t v = r.begin(); v != r.end(); ++v) {
            double sum = 0.0;
            for (std::size_t i = 0; i < samples.size(); ++i) {
                openvdb::Vec3d q = openvdb::Vec3d(samples.positions[i]) - radius * openvdb::Vec3d(samples.normals[i]);
                if ((q - centres[v]).lengthSqr() <= sigma2) sum += samples.areas[i];
            }
            apt[v] = sum;
        }
    });
    return apt;
}

struct BruteForceEstimate {
    double secondsPerVoxel = 0;                     ///< one voxel at one radius, all threads
    double medianDifference = 0, maxDifference = 0; ///< |literal - fast| / the grid's maximum
};

/// Times the brute force on `gStudy.bruteVoxels` active voxels (evenly strided) of three of the
/// scale grids, and compares its values with the fast ones there.
BruteForceEstimate bruteForce(const Scene& scene, const vdb::MultiscaleAreaProjection<openvdb::FloatGrid>& result,
                              double kernelScale) {
    BruteForceEstimate out;
    std::vector<double> differences;
    double seconds = 0;
    std::size_t voxels = 0;
    const std::size_t n = result.radii.size();
    for (std::size_t i : {std::size_t(0), n / 2, n - 1}) {
        const openvdb::FloatGrid& grid = *result.scales[i];
        const double radius = result.radii[i];
        const std::size_t stride = std::max<openvdb::Index64>(1, grid.activeVoxelCount() / gStudy.bruteVoxels);
        std::vector<openvdb::Vec3d> centres;
        std::vector<double> fast;
        std::size_t k = 0;
        for (auto it = grid.cbeginValueOn(); it && centres.size() < std::size_t(gStudy.bruteVoxels); ++it, ++k)
            if (k % stride == 0) {
                centres.push_back(grid.indexToWorld(it.getCoord()));
                fast.push_back(*it);
            }
        float maxV = 0;
        for (auto it = grid.cbeginValueOn(); it; ++it) maxV = std::max(maxV, *it);
        auto start = std::chrono::steady_clock::now();
        std::vector<double> apt = bruteForceApt(scene.samples, radius, kernelScale * radius, centres);
        seconds += secondsSince(start);
        voxels += centres.size();
        for (std::size_t v = 0; v < centres.size(); ++v)
            differences.push_back(std::abs(apt[v] / (4 * M_PI * radius * radius) - fast[v]) / maxV);
    }
    out.secondsPerVoxel = seconds / double(voxels);
    std::sort(differences.begin(), differences.end());
    out.medianDifference = differences[differences.size() / 2];
    out.maxDifference = differences.back();
    return out;
}

struct PerRadius {
    double radius = 0, splatSeconds = 0;
    double sumSeconds = 0, directSeconds = 0, fourierSeconds = 0; ///< automatic choice, each route forced
    std::size_t splatVoxels = 0, activeVoxels = 0;
};

/// The per-radius split of the time (projection, kernel sum by the automatic choice and by each
/// route forced) and the splat's size, timed one radius at a time outside
/// multiscaleAreaProjection (which adds the JMAPT/SMAPT merge).
std::vector<PerRadius> perRadiusBreakdown(const Scene& scene) {
    std::vector<PerRadius> rows;
    const vdb::AreaProjectionSettings settings = bodySettings();
    auto kernelSum =
        [&](const openvdb::DoubleGrid& splat, double radius, vdb::KernelSumMethod method, double& seconds) {
        auto start = std::chrono::steady_clock::now();
        auto grid = vdb::areaKernelSum<openvdb::FloatGrid>(splat, settings.kernel, settings.kernelScale * radius, 1.0,
                                                           nullptr, 0.0, method);
        seconds = secondsSince(start);
        return grid->activeVoxelCount();
    };
    for (double radius : gStudy.radii()) {
        PerRadius row;
        row.radius = radius;
        auto start = std::chrono::steady_clock::now();
        openvdb::DoubleGrid::Ptr splat = vdb::projectArea(scene.samples, radius, settings.voxelSize, settings.side);
        row.splatSeconds = secondsSince(start);
        row.splatVoxels = splat->activeVoxelCount();
        row.activeVoxels = kernelSum(*splat, radius, vdb::KernelSumMethod::Automatic, row.sumSeconds);
        kernelSum(*splat, radius, vdb::KernelSumMethod::Direct, row.directSeconds);
        kernelSum(*splat, radius, vdb::KernelSumMethod::Fourier, row.fourierSeconds);
        rows.push_back(row);
    }
    return rows;
}

double bodyFloorSeconds(const Scene& scene) {
    const vdb::AreaProjectionSettings settings = bodySettings();
    auto start = std::chrono::steady_clock::now();
    for (double r : gStudy.radii())
        benchmark::DoNotOptimize(vdb::projectArea(scene.samples, r, settings.voxelSize, settings.side));
    return secondsSince(start);
}

/// Writes the stack as apt.multiscale + vdb.export would; returns the file size in bytes.
double writtenBytes(const vdb::MultiscaleAreaProjection<openvdb::FloatGrid>& result) {
    openvdb::GridCPtrVec grids(result.scales.begin(), result.scales.end());
    grids.push_back(result.jmapt);
    grids.push_back(result.smapt);
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("soma_bench_apt_" + std::to_string(getpid()) + ".vdb");
    vdb::writeGrids(path, grids);
    double bytes = double(std::filesystem::file_size(path));
    std::filesystem::remove(path);
    return bytes;
}

void BM_BodyMapt(benchmark::State& state) {
    const Scene& scene = bodyScene(gStudy.voxel);
    const std::vector<double> radii = gStudy.radii();
    const vdb::AreaProjectionSettings settings = bodySettings();
    const double floor = bodyFloorSeconds(scene);
    vdb::MultiscaleAreaProjection<openvdb::FloatGrid> result;
    double seconds = 0, peak = 0, before = 0;
    for (auto _ : state) {
        result = {};
        PeakMemory memory;
        auto start = std::chrono::steady_clock::now();
        result = vdb::multiscaleAreaProjection(scene.samples, radii, settings, true);
        seconds = secondsSince(start);
        memory.stop();
        peak = memory.peak();
        before = memory.before();
    }
    // The same call again: the process's first call pays for fresh pages (about 1 GB of output
    // leaves, the splats, the Fourier box) that a later one finds in the heap.
    result = {};
    auto again = std::chrono::steady_clock::now();
    result = vdb::multiscaleAreaProjection(scene.samples, radii, settings, true);
    const double secondSeconds = secondsSince(again);
    // The baseline in the same process: every radius by the direct sum (the route before FFTs).
    // Its scale grids are not kept (keeping them as well would hold both stacks, 1.8 GB, at once),
    // which spares it their memory and makes the ratio to the timed run a slight underestimate.
    vdb::AreaProjectionSettings direct = settings;
    direct.sumMethod = vdb::KernelSumMethod::Direct;
    auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(vdb::multiscaleAreaProjection(scene.samples, radii, direct, false).jmapt);
    const double directSeconds = secondsSince(start);
    std::size_t active = 0, minActive = SIZE_MAX, maxActive = 0, gridBytes = 0;
    for (const auto& g : result.scales) {
        active += g->activeVoxelCount();
        minActive = std::min<std::size_t>(minActive, g->activeVoxelCount());
        maxActive = std::max<std::size_t>(maxActive, g->activeVoxelCount());
        gridBytes += g->memUsage();
    }
    // The dense grid of the same extent: the bounding box of everything any scale touches.
    const openvdb::CoordBBox box = result.jmapt->evalActiveVoxelBoundingBox();
    const double dense = double(box.volume());
    gBodyStudyRan = true;
    const BruteForceEstimate brute = bruteForce(scene, result, settings.kernelScale);
    const double bruteSeconds = brute.secondsPerVoxel * double(active);
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);

    state.counters["triangles"] = double(scene.triangles);
    state.counters["samples"] = double(scene.samples.size());
    state.counters["radii"] = double(radii.size());
    state.counters["floor_s"] = floor;
    state.counters["x_floor"] = seconds / floor;
    state.counters["second_s"] = secondSeconds;
    state.counters["second_x_floor"] = secondSeconds / floor;
    state.counters["direct_s"] = directSeconds;
    state.counters["direct_x_floor"] = directSeconds / floor;
    state.counters["direct_over_auto"] = directSeconds / seconds;
    state.counters["brute_s_est"] = bruteSeconds;
    state.counters["brute_over_fast"] = bruteSeconds / seconds;
    state.counters["brute_med_diff"] = brute.medianDifference;
    state.counters["brute_max_diff"] = brute.maxDifference;
    state.counters["peak_MB"] = peak / 1e6;
    state.counters["peak_delta_MB"] = (peak - before) / 1e6;
    state.counters["maxrss_MB"] = double(usage.ru_maxrss) / 1e3;
    state.counters["grids_MB"] = double(gridBytes + result.jmapt->memUsage() + result.smapt->memUsage()) / 1e6;
    state.counters["active_mean"] = double(active) / double(radii.size());
    state.counters["active_min"] = double(minActive);
    state.counters["active_max"] = double(maxActive);
    state.counters["active_jmapt"] = double(result.jmapt->activeVoxelCount());
    state.counters["file_MB"] = writtenBytes(result) / 1e6;
    state.counters["dense_voxels"] = dense;
    state.counters["dense_MB_all"] = dense * 4.0 * double(radii.size() + 2) / 1e6; // float, every grid
    state.counters["active_of_dense"] = double(active) / double(radii.size()) / dense;
}

/// Sparsity of the Gaussian kernel's output at one radius (10 cm) against the sphere kernel's,
/// unpruned and at MAPT tolerances 1e-4, 1e-3, 1e-2 (AreaProjectionSettings::gaussianTolerance).
void BM_BodyGaussianSparsity(benchmark::State& state) {
    const Scene& scene = bodyScene(gStudy.voxel);
    const double radius = 0.1, scale = 1.0 / (4 * M_PI * radius * radius);
    const vdb::AreaProjectionSettings settings = bodySettings();
    openvdb::DoubleGrid::Ptr splat = vdb::projectArea(scene.samples, radius, settings.voxelSize, settings.side);
    const double sigma = settings.kernelScale * radius;
    double sphereActive = 0, sphereSeconds = 0;
    for (auto _ : state) {
        auto start = std::chrono::steady_clock::now();
        sphereActive =
            double(vdb::areaKernelSum<openvdb::FloatGrid>(*splat, vdb::ProjectionKernel::Sphere, sigma, scale)
                       ->activeVoxelCount());
        sphereSeconds = secondsSince(start);
    }
    state.counters["sphere_active"] = sphereActive;
    for (double tolerance : {0.0, 1e-4, 1e-3, 1e-2}) {
        auto start = std::chrono::steady_clock::now();
        auto grid = vdb::areaKernelSum<openvdb::FloatGrid>(*splat, vdb::ProjectionKernel::Gaussian, sigma, scale,
                                                           nullptr, tolerance);
        const double seconds = secondsSince(start);
        char name[64];
        std::snprintf(name, sizeof name, "gauss_t%.0e_x_sphere_active", tolerance);
        state.counters[name] = double(grid->activeVoxelCount()) / sphereActive;
        if (tolerance == 0.0) state.counters["gauss_x_sphere_time"] = seconds / sphereSeconds;
    }
    // The Gaussian's two routes, unpruned: the three sparse passes and the FFT.
    for (auto [name, method] : {std::pair{"gauss_passes_s", vdb::KernelSumMethod::Direct},
                                std::pair{"gauss_fourier_s", vdb::KernelSumMethod::Fourier}}) {
        auto start = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(vdb::areaKernelSum<openvdb::FloatGrid>(*splat, vdb::ProjectionKernel::Gaussian, sigma,
                                                                        scale, nullptr, 0.0, method));
        state.counters[name] = secondsSince(start);
    }
}

void BM_BodyFloor(benchmark::State& state) {
    const Scene& scene = bodyScene(gStudy.voxel);
    for (auto _ : state) benchmark::DoNotOptimize(bodyFloorSeconds(scene));
    state.counters["samples"] = double(scene.samples.size());
}

void printPerRadius() {
    if (!gBodyStudyRan) return;
    const Scene& scene = bodyScene(gStudy.voxel);
    std::printf("\nbody study per radius (voxel %.3f m, sphere kernel, c = 0.5, inward)\n", gStudy.voxel);
    std::printf("%8s %8s %12s %12s %10s %10s %10s %10s\n", "R_m", "sigma_vx", "splat_vox", "active_vox", "splat_s",
                "sum_s", "direct_s", "fourier_s");
    double splat = 0, sum = 0, direct = 0, fourier = 0;
    for (const PerRadius& row : perRadiusBreakdown(scene)) {
        std::printf("%8.4f %8.2f %12zu %12zu %10.4f %10.4f %10.4f %10.4f\n", row.radius,
                    0.5 * row.radius / gStudy.voxel, row.splatVoxels, row.activeVoxels, row.splatSeconds,
                    row.sumSeconds, row.directSeconds, row.fourierSeconds);
        splat += row.splatSeconds;
        sum += row.sumSeconds;
        direct += row.directSeconds;
        fourier += row.fourierSeconds;
    }
    std::printf("total: splat %.3f s, kernel sum %.3f s (automatic), %.3f s (direct only), %.3f s (Fourier only)\n",
                splat, sum, direct, fourier);
}

} // namespace

int main(int argc, char** argv) {
    bool shortMode = false;
    std::vector<char*> args;
    for (int i = 0; i < argc; ++i) {
        if (std::strcmp(argv[i], "--short") == 0)
            shortMode = true;
        else
            args.push_back(argv[i]);
    }
    int count = int(args.size());
    if (shortMode) {
        gStudy.voxel = 0.01;
        gStudy.radiusCount = 8;
        gStudy.bruteVoxels = 8;
    } else {
        // Arguments: voxel = s / divisor; kernel (0 sphere, 1 Gaussian, 2 Gaussian by its passes only).
        benchmark::RegisterBenchmark("BM_SplatOnly10Radii", BM_SplatOnly10Radii)
            ->Arg(1)
            ->Arg(4)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
        benchmark::RegisterBenchmark("BM_Mapt10Radii", BM_Mapt10Radii)
            ->Args({1, 0})
            ->Args({4, 0})
            ->Args({4, 1})
            ->Args({4, 2})
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
        benchmark::RegisterBenchmark("BM_Mapt10RadiiOneThread", BM_Mapt10RadiiOneThread)
            ->Args({4})
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
    using Body = std::pair<const char*, void (*)(benchmark::State&)>;
    for (const auto& [name, run] : {Body{"BM_BodyFloor", BM_BodyFloor}, Body{"BM_BodyMapt", BM_BodyMapt},
                                    Body{"BM_BodyGaussianSparsity", BM_BodyGaussianSparsity}})
        benchmark::RegisterBenchmark(name, run)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::Initialize(&count, args.data());
    if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    printPerRadius();
    return 0;
}
