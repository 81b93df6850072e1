#!/usr/bin/env python3
"""Human ranges for measure.trunk_profiles' and measure.standard's plausibility checks
(nodes/measure/plausibility.cpp).

From the ANSUR II (US Army 2012: 4,082 men, 1,986 women, mm) and NHANES 2017-2020 (US adults:
about 8,300, cm) tables in ../shared/data/population/ (not committed): for every ratio the checks
use, the 0.05th and 99.95th percentiles over all adults of both surveys and both sexes, widened
by the stated margin (our trunk-profile waist is the narrowest section above the hips, smaller
than the surveys' waist at the omphalion or iliac crest, so its lower margin is wider). Prints the
constants to paste and the share of each survey's subjects each check flags (its false alarms).

    scripts/plausibility_ranges.py [../shared/data/population]
"""

import csv
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DENSITY_LOW, DENSITY_HIGH = 980.0, 1100.0  # kg/m^3, whole body with lungs (lean to obese)


def ansur(folder):
    rows = []
    for sex in ["MALE", "FEMALE"]:
        with open(os.path.join(folder, "ANSUR_II_%s_Public.csv" % sex), newline="", encoding="latin-1") as f:
            for r in csv.DictReader(f):
                h = float(r["stature"]) / 1000
                rows.append({"stature": h, "waist": float(r["waistcircumference"]) / 1000 / h,
                             "hip": float(r["buttockcircumference"]) / 1000 / h,
                             "whr": float(r["waistcircumference"]) / float(r["buttockcircumference"]),
                             "trunk": (float(r["acromialheight"]) - float(r["crotchheight"])) / 1000 / h,
                             "weight": float(r["weightkg"]) / 10 / h ** 3})
    return rows


def nhanes(folder):
    rows = []
    for sex in ["male", "female"]:
        with open(os.path.join(folder, "nhanes_adult_%s_bmx_2020.csv" % sex), newline="") as f:
            for r in csv.DictReader(l for l in f if not l.startswith("#")):
                try:
                    h, w, wc, hc = (float(r[k]) for k in ["BMXHT", "BMXWT", "BMXWAIST", "BMXHIP"])
                except ValueError:
                    continue  # a missing measurement
                h /= 100
                rows.append({"stature": h, "waist": wc / 100 / h, "hip": hc / 100 / h, "whr": wc / hc, "weight": w / h ** 3})
    return rows


# measure.standard's Table 1 ids and the ANSUR II columns (mm) that measure the same or the
# nearest thing: a function of one subject's row. Where the survey's definition differs from ours,
# the margins below are wider (comment). Table 1's humerus, wrist and knee breadths have no ANSUR
# II column and get no range check.
def col(name):
    return lambda r: float(r[name])


TABLE1 = [
    ("head_girth", col("headcircumference"), 0.85, 1.15),
    ("neck_girth", col("neckcircumference"), 0.85, 1.15),
    ("arm_girth_relaxed", col("bicepscircumferenceflexed"), 0.70, 1.15),  # ANSUR's is flexed: larger
    ("forearm_girth", col("forearmcircumferenceflexed"), 0.75, 1.15),     # flexed
    ("wrist_girth", col("wristcircumference"), 0.85, 1.15),
    ("chest_girth", col("chestcircumference"), 0.85, 1.15),
    ("waist_girth", col("waistcircumference"), 0.80, 1.15),
    ("hip_girth", col("buttockcircumference"), 0.85, 1.15),
    # mid-thigh lies between ANSUR's thigh (at the gluteal furrow) and lower thigh (above the knee)
    ("mid_thigh_girth", lambda r: (float(r["thighcircumference"]) + float(r["lowerthighcircumference"])) / 2, 0.75, 1.25),
    ("calf_girth", col("calfcircumference"), 0.85, 1.15),
    ("ankle_girth", col("anklecircumference"), 0.80, 1.20),
    ("acromion_radiale_length", col("acromionradialelength"), 0.85, 1.15),
    ("radiale_stylion_length", col("radialestylionlength"), 0.85, 1.15),
    ("midstylion_dactylion_length", col("handlength"), 0.85, 1.15),          # ANSUR: wrist crease to dactylion
    ("iliospinale_height", col("iliocristaleheight"), 0.80, 1.10),           # the crest lies above the spine
    ("trochanterion_height", col("trochanterionheight"), 0.85, 1.15),
    ("trochanterion_tibiale_length", lambda r: float(r["trochanterionheight"]) - float(r["tibialheight"]), 0.85, 1.20),
    ("tibiale_height", col("tibialheight"), 0.85, 1.15),
    ("tibiale_sphyrion_length", lambda r: float(r["tibialheight"]) - float(r["lateralmalleolusheight"]), 0.80, 1.20),
    ("foot_length", col("footlength"), 0.85, 1.15),
    ("biacromial_breadth", col("biacromialbreadth"), 0.85, 1.15),
    ("biiliocristal_breadth", col("bicristalbreadth"), 0.85, 1.15),
    ("chest_breadth", col("chestbreadth"), 0.85, 1.15),
    ("chest_depth", col("chestdepth"), 0.85, 1.15),
    ("bimalleolar_breadth", col("bimalleolarbreadth"), 0.85, 1.15),
]


def table1(folder):
    """Per ANSUR II subject: {id: value / stature} for every TABLE1 entry."""
    rows = []
    for sex in ["MALE", "FEMALE"]:
        with open(os.path.join(folder, "ANSUR_II_%s_Public.csv" % sex), newline="", encoding="latin-1") as f:
            for r in csv.DictReader(f):
                h = float(r["stature"])
                rows.append({key: fn(r) / h for key, fn, _, _ in TABLE1})
    return rows


def quantile(values, q):
    v = sorted(values)
    return v[min(len(v) - 1, max(0, int(round(q * (len(v) - 1)))))]


# (key, what, margin below, margin above)
CHECKS = [("stature", "stature, m", 0.95, 1.05), ("waist", "waist girth / stature", 0.80, 1.10),
          ("hip", "hip girth / stature", 0.90, 1.10), ("whr", "waist / hip girth", 0.80, 1.10),
          ("trunk", "trunk height (crotch to acromion) / stature", 0.85, 1.15),
          ("weight", "body volume / stature^3 (from weight / stature^3 and a density of 980-1100 kg/m^3)", 0.90, 1.10)]


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "..", "shared", "data", "population")
    a, n = ansur(folder), nhanes(folder)
    print("// %d ANSUR II and %d NHANES adults; p0.05 and p99.95 of both, widened" % (len(a), len(n)))
    for key, what, below, above in CHECKS:
        values = [r[key] for r in a + n if key in r]
        lo, hi = quantile(values, 0.0005) * below, quantile(values, 0.9995) * above
        if key == "weight":  # body volume / stature^3 = weight / stature^3 / density
            lo, hi = lo / DENSITY_HIGH, hi / DENSITY_LOW
            flagged = lambda r: not (lo <= r[key] / DENSITY_HIGH and r[key] / DENSITY_LOW <= hi)
        else:
            flagged = lambda r: not (lo <= r[key] <= hi)
        share = lambda rows: 100.0 * sum(flagged(r) for r in rows if key in r) / max(1, sum(key in r for r in rows))
        print("%-8s %.4g .. %.4g   (%s; flags %.2f%% of ANSUR II, %s of NHANES)" % (
            key, lo, hi, what, share(a), "%.2f%%" % share(n) if any(key in r for r in n) else "-"))
    t = table1(folder)
    print("// measure.standard (Table 1): value / stature, p0.05 and p99.95 of %d ANSUR II soldiers, widened" % len(t))
    for key, _, below, above in TABLE1:
        values = [r[key] for r in t]
        lo, hi = quantile(values, 0.0005) * below, quantile(values, 0.9995) * above
        flagged = sum(not (lo <= v <= hi) for v in values)
        print('    {"%s", %.4g, %.4g}, // flags %.2f%% of ANSUR II' % (key, lo, hi, 100.0 * flagged / len(values)))


if __name__ == "__main__":
    main()
