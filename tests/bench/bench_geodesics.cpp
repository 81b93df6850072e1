// Geodesic surface lengths: a plain program printing docs/anthropometry.md's figures:
// method errors on a sphere (great circle) by Steiner points per edge, and on the built-in body's
// surface-length definitions heat vs exact (watertight truth mesh) and the thesis's hole-jumping
// distance map on the raw virtual scan, with times. Release build; not in ctest.
#include "hw/phantoms.h"
#include "hw/scanner/scanner.h"
#include "hw/subjects/body.h"
#include "nodes/measure/standard_measures.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

using namespace soma;
using measure::GeodesicMethod;
using measure::Point;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

measure::GeodesicOptions options(GeodesicMethod m, int steiner = 3) {
    measure::GeodesicOptions o;
    o.method = m, o.steinerPoints = steiner;
    return o;
}

void sphereErrors() {
    const double R = 0.2, angle = 100 * M_PI / 180;
    Point a{R, 0, 0}, b{R * std::cos(angle), R * std::sin(angle) * std::cos(0.3), R * std::sin(angle) * std::sin(0.3)};
    std::printf("sphere R 200 mm, great-circle arc %.2f mm: error vs the arc (%%) and time\n", R * angle * 1e3);
    for (int level : {3, 4, 5}) {
        io::Mesh s = hw::sphere(R, level);
        std::printf(" %zu faces:", s.triangleCount());
        auto run = [&](const char* name, const measure::GeodesicOptions& o) {
            auto t0 = std::chrono::steady_clock::now();
            measure::SurfacePath p = measure::geodesicPath(s, {a, b}, o);
            std::printf("  %s %+.3f%% %.3fs", name, (p.length / (R * angle) - 1) * 100, seconds(t0));
        };
        run("exact", options(GeodesicMethod::Exact));
        run("heat", options(GeodesicMethod::Heat));
        for (int k : {0, 1, 3, 5}) {
            char name[32];
            std::snprintf(name, sizeof name, "map k=%d", k);
            run(name, options(GeodesicMethod::DistanceMap, k));
        }
        std::printf("\n");
    }
}

std::map<std::string, Point> landmarksOf(const hw::Subject& s) {
    std::map<std::string, Point> lm;
    for (const hw::Landmark& l : s.landmarks) lm[l.name] = {l.position[0], l.position[1], l.position[2]};
    return lm;
}

void bodyComparison() {
    hw::Subject subject = hw::makeBodySubject(hw::bodyPreset("female-average"), hw::posePreset("standard"), {0.006, 3});
    std::map<std::string, Point> lm = landmarksOf(subject);
    measure::BodyFrame frame = measure::bodyFrame(lm);
    hw::Scan scan = hw::scanSubject(subject, hw::ScannerParameters{}, 11);
    std::printf("female-average standard, truth mesh %zu faces, raw scan %zu faces\n", subject.mesh.triangleCount(),
                scan.mesh.triangleCount());
    std::printf("%-34s %10s %10s %10s %10s %8s %10s %8s\n", "id", "exact mm", "heat mm", "map mm", "scan map",
                "bridged", "heat-ex %", "");
    for (const measure::Definition& d : measure::surfaceLengthDefinitions()) {
        double t[4];
        measure::Result r[4];
        const measure::GeodesicOptions o[3] = {options(GeodesicMethod::Exact), options(GeodesicMethod::Heat),
                                               options(GeodesicMethod::DistanceMap)};
        for (int i = 0; i < 4; ++i) {
            auto t0 = std::chrono::steady_clock::now();
            r[i] = measure::measure(d, i < 3 ? subject.mesh : scan.mesh, lm, frame,
                                    i < 3 ? o[i] : options(GeodesicMethod::DistanceMap));
            t[i] = seconds(t0);
        }
        std::printf(
            "%-34s %10.1f %10.1f %10.1f %10.1f %8.1f %+10.2f   times exact %.2fs heat %.2fs map %.2fs scan %.2fs %s\n",
            d.id.c_str(), r[0].value * 1e3, r[1].value * 1e3, r[2].value * 1e3, r[3].value * 1e3,
            r[3].bridgedLength * 1e3, (r[1].value / r[0].value - 1) * 100, t[0], t[1], t[2], t[3],
            r[3].missingReason.c_str());
    }
}

} // namespace

int main() {
    sphereErrors();
    bodyComparison();
    return 0;
}
