#!/usr/bin/env python3
"""Prints the ANSUR II summary table committed in hw/subjects/ansur_stats.cpp.

Usage: scripts/ansur_stats.py ../shared/data/population
Only means, SDs and correlations of a few columns leave the CSVs (the files stay in shared/).
"""
import csv, math, sys

COLUMNS = ["stature", "chestcircumference", "waistcircumference", "buttockcircumference",
           "biacromialbreadth", "acromionradialelength", "radialestylionlength", "crotchheight",
           "thighcircumference", "calfcircumference", "bicepscircumferenceflexed",
           "forearmcircumferenceflexed", "neckcircumference", "weightkg"]

def stats(path):
    with open(path, newline="", encoding="latin-1") as f:
        rows = [[float(r[c]) for c in COLUMNS] for r in csv.DictReader(f)]
    n, k = len(rows), len(COLUMNS)
    mean = [sum(r[j] for r in rows) / n for j in range(k)]
    cov = [[sum((r[a] - mean[a]) * (r[b] - mean[b]) for r in rows) / (n - 1) for b in range(k)] for a in range(k)]
    sd = [math.sqrt(cov[j][j]) for j in range(k)]
    corr = [[cov[a][b] / (sd[a] * sd[b]) for b in range(k)] for a in range(k)]
    return n, mean, sd, corr

def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "../shared/data/population"
    print("// columns: " + ", ".join(COLUMNS) + " (mm; weightkg in 0.1 kg)")
    for sex in ("FEMALE", "MALE"):
        n, mean, sd, corr = stats(f"{folder}/ANSUR_II_{sex}_Public.csv")
        print(f"// {sex.lower()}: n = {n}")
        print("{{" + ", ".join(f"{m:.1f}" for m in mean) + "},")
        print(" {" + ", ".join(f"{s:.2f}" for s in sd) + "},")
        print(" {" + ",\n  ".join("{" + ", ".join(f"{c:.3f}" for c in row) + "}" for row in corr) + "}},")

main()
