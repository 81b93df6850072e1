// The area projection transform's closed forms on a sphere and a cylinder, and the symmetry
// scale estimated from a MAPT profile over radii.
#include "vdb/area_projection.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soma::vdb {

namespace {

/// Simpson's rule on [a, b].
template <typename F>
double integrate(const F& f, double a, double b, int n = 2000) {
    double h = (b - a) / n, sum = f(a) + f(b);
    for (int i = 1; i < n; ++i) sum += f(a + i * h) * (i % 2 ? 4 : 2);
    return sum * h / 3;
}

} // namespace

double sphereCentreMapt(double R, double r, double c) { return std::abs(R - r) <= c * r ? (R / r) * (R / r) : 0.0; }

double cylinderAxisMapt(double R, double r, double c) {
    double v = c * c * r * r - (R - r) * (R - r);
    return v > 0 ? R * std::sqrt(v) / (r * r) : 0.0;
}

double sphereJmaptPeak(double c) { return (1 + c) * (1 + c); }
double sphereJmaptPeakRatio(double c) { return 1 / (1 + c); }

namespace {
double cylinderPeakU(double c) { return (3 + std::sqrt(1 + 8 * c * c)) / 4; }
} // namespace

double cylinderJmaptPeak(double c) {
    double u = cylinderPeakU(c);
    return u * std::sqrt(std::max(0.0, c * c - (u - 1) * (u - 1)));
}
double cylinderJmaptPeakRatio(double c) { return 1 / cylinderPeakU(c); }

SymmetryScale estimateSymmetryScale(const std::vector<double>& radii, const std::vector<double>& profile, double c) {
    if (radii.size() != profile.size())
        throw std::invalid_argument("estimateSymmetryScale: one value per radius expected");
    SymmetryScale out;
    const std::size_t n = radii.size();
    if (n == 0) return out;
    // Weighted harmonic mean with w = MAPT R^-1/2 dR (dR: the spacing around each radius).
    double sw = 0.0, swu = 0.0;
    std::size_t peak = 0;
    for (std::size_t i = 0; i < n; ++i) {
        double m = std::max(0.0, profile[i]);
        if (m > profile[peak]) peak = i;
        double dr =
            n == 1 ? 1.0
                   : (radii[std::min(n - 1, i + 1)] - radii[i == 0 ? 0 : i - 1]) / (i == 0 || i == n - 1 ? 1.0 : 2.0);
        double w = m / std::sqrt(radii[i]) * dr;
        sw += w;
        swu += w / radii[i];
    }
    if (!(sw > 0.0)) return out;
    out.meanRadius = sw / swu;
    out.peakValue = profile[peak];
    out.peakRadius = radii[peak];
    if (peak > 0 && peak + 1 < n) {
        double a = profile[peak - 1], b = profile[peak], d = profile[peak + 1];
        double curvature = a - 2 * b + d;
        // Only a rounded peak: at the sphere's step edge a parabola would move it half a step.
        if (curvature < 0 && a >= 0.5 * b && d >= 0.5 * b) {
            double delta = std::clamp(0.5 * (a - d) / curvature, -0.5, 0.5);
            out.peakRadius =
                radii[peak] + delta * (delta > 0 ? radii[peak + 1] - radii[peak] : radii[peak] - radii[peak - 1]);
        }
    }
    // Bias of the mean, E[u] under density A(u) sqrt(u) on [1 - c, 1 + c]: sphere A = 1,
    // cylinder A = sqrt(c^2 - (u - 1)^2) / u.
    auto semicircle = [c](double u) { return std::sqrt(std::max(0.0, c * c - (u - 1) * (u - 1))); };
    const double lo = 1 - c, hi = 1 + c;
    const double eSphere = integrate([](double u) { return u * std::sqrt(u); }, lo, hi) /
                           integrate([](double u) { return std::sqrt(u); }, lo, hi);
    const double eCylinder = integrate([&](double u) { return semicircle(u) * std::sqrt(u); }, lo, hi) /
                             integrate([&](double u) { return semicircle(u) / std::sqrt(u); }, lo, hi);
    // Where the peak sits relative to the mean tells the shapes apart.
    const double tSphere = eSphere * sphereJmaptPeakRatio(c), tCylinder = eCylinder * cylinderJmaptPeakRatio(c);
    const double t = out.peakRadius / out.meanRadius;
    out.sphericity = std::clamp((t - tCylinder) / (tSphere - tCylinder), 0.0, 1.0);
    out.radius = out.meanRadius * (eCylinder + out.sphericity * (eSphere - eCylinder));
    return out;
}

} // namespace soma::vdb
