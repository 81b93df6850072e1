#include "nodes/measure/plausibility.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace soma::measure {
namespace {

/// scripts/plausibility_ranges.py on ANSUR II (6,068) and NHANES 2017-2020 (8,302 adults).
struct Range {
    const char* what;
    double lo, hi;
};
constexpr Range kStature{"an adult stature", 1.338, 2.076};                           // m; flags 0.00% of ANSUR II
constexpr Range kWaistPerStature{"the adult waist girth / stature", 0.301, 1.071};    // 0.00%
constexpr Range kHipPerStature{"the adult hip girth / stature", 0.4171, 1.152};      // 0.00%
constexpr Range kWaistPerHip{"the adult waist / hip girth", 0.5617, 1.285};          // 0.00%
constexpr Range kTrunkPerStature{"the adult trunk height / stature", 0.2483, 0.4487}; // 0.00%
constexpr Range kVolumePerStature3{"the adult body volume / stature^3", 0.00752, 0.04276}; // 0.00%

constexpr double kMinHipFill = 0.9; ///< section area / area inside the hip tape

void inRange(std::vector<Implausible>& out, const char* measure, double value, double per, const Range& r, const char* unit) {
    const double ratio = value / per;
    if (std::isfinite(ratio) && ratio >= r.lo && ratio <= r.hi) return;
    out.push_back({measure, per == 1.0 ? fmt::format("{} {:.4g} {} is outside {} ({:.4g}-{:.4g})", measure, value, unit, r.what, r.lo, r.hi)
                                       : fmt::format("{} {:.4g} {} is {:.3g} x the stature's measure, outside {} ({:.4g}-{:.4g})",
                                                     measure, value, unit, ratio, r.what, r.lo, r.hi)});
}

const TrunkSlice* sliceAt(const TrunkProfile& p, double s) {
    const TrunkSlice* best = nullptr;
    for (const TrunkSlice& x : p.slices)
        if (!best || std::abs(x.s - s) < std::abs(best->s - s)) best = &x;
    return best;
}

} // namespace

std::vector<Implausible> implausibleValues(const TrunkDescriptors& d, const TrunkProfile& profile, double stature, double bodyVolume) {
    std::vector<Implausible> out;
    inRange(out, "stature", stature, 1.0, kStature, "m");
    inRange(out, "waist_girth", d.waistGirth, stature, kWaistPerStature, "m");
    inRange(out, "hip_girth", d.hipGirth, stature, kHipPerStature, "m");
    inRange(out, "waist_hip_ratio", d.waistGirth / d.hipGirth, 1.0, kWaistPerHip, "");
    inRange(out, "trunk_height", d.trunkHeight, stature, kTrunkPerStature, "m");
    inRange(out, "body_volume", bodyVolume, stature * stature * stature, kVolumePerStature3, "m^3");
    // Levels in order along the trunk. (A hip on the lowest slice above the crotch is no sign of
    // a wrong value: MakeHuman's base mesh has its widest tape there, 96.6 cm against its README's
    // 97.4 cm loop.)
    if (!(d.waistLevel > d.hipLevel)) out.push_back({"waist_level", fmt::format("waist_level: waist at {:.3f} m, not above the hip at {:.3f} m", d.waistLevel, d.hipLevel)});
    if (!(d.waistLevel < d.trunkHeight))
        out.push_back({"waist_level", fmt::format("waist_level: waist at {:.3f} m, not below the shoulders at {:.3f} m", d.waistLevel, d.trunkHeight)});
    // A hip tape across legs set apart spans the gap between them (SCAPE's man: 1.26-1.33 m where
    // the section fills 86-89% of the tape, 1.06-1.16 m where it fills 93-97%; our bodies 97-100%).
    if (d.hipFill < kMinHipFill)
        out.push_back({"hip_girth", fmt::format("hip_girth: the hip tape {:.4g} m spans a gap between the legs: the section fills {:.0f}% of it "
                                                "(under {:.0f}%): legs apart, it is not the hip's girth",
                                                d.hipGirth, 100 * d.hipFill, 100 * kMinHipFill)});
    // A convex tape around a section is at least twice its larger diameter (a segment's perimeter)
    // and at most pi times its diagonal (the widest a convex set of that box can be round).
    if (const TrunkSlice* w = sliceAt(profile, d.waistLevel)) {
        const double lo = 2 * std::max(w->ap, w->lateral), hi = M_PI * std::hypot(w->ap, w->lateral), tol = 0.005;
        if (w->circumference < lo - tol || w->circumference > hi + tol)
            out.push_back({"waist_girth", fmt::format("waist_girth: the waist's section tape {:.4g} m does not fit its diameters {:.4g} x {:.4g} m "
                                                      "(between {:.4g} and {:.4g} m)",
                                                      w->circumference, w->ap, w->lateral, lo, hi)});
    }
    return out;
}

} // namespace soma::measure
