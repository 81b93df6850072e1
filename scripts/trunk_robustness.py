#!/usr/bin/env python3
"""Trunk-descriptor robustness on virtual scans: each MakeHuman build and posture is
measured by measure.trunk_profiles twice, on its watertight source mesh and on a virtual scan of
it (holes, noise, floor, outliers; cleaned, remeshed, segmented), by pipelines/trunk_robustness.yaml.
The report counts how often the scan's value leaves the ISO 20685-1 allowance around the source's.

Usage: scripts/trunk_robustness.py [--soma build/release/soma] [--cache DIR] [--report docs/studies/trunk_robustness.md]
       [--quick]   (2 subjects instead of 20)   [--note TEXT]   (added under the introduction)
Needs ../shared/data/makehuman (or $SOMA_SHARED_DATA). Cold: about 16 s per subject on 2 cores.
"""
import argparse, csv, os, subprocess, sys, tempfile, time

BUILDS = [("female thin", 0, 0.5, 0), ("female average", 0, 0.5, 0.5), ("female obese", 0, 0.5, 1),
          ("male average", 1, 0.5, 0.5), ("male obese", 1, 0, 1)]
POSES = ["rest", "arms-relaxed", "arms-touching", "legs-touching"]
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the repository, whatever the working folder

# (column, allowance, unit) -- absolute allowances from ISO 20685-1 by kind (4 mm breadths and
# heights, 5 mm depths and lengths, 9 mm large girths); "%" is 1% of the source's value, the
# issue's rule for volumes and ratios, also used for areas and curvatures, which ISO does not list.
DESCRIPTORS = [
    ("ap_max [m]", 0.005, "m"), ("md_max [m]", 0.004, "m"), ("area_max [m^2]", 0.01, "%"),
    ("trunk_height [m]", 0.005, "m"), ("height_md_ratio", 0.01, "%"), ("trunk_volume [m^3]", 0.01, "%"),
    ("abdomen_subvolume [m^3]", 0.01, "%"), ("circ_min_max_ratio", 0.01, "%"), ("area_min_max_ratio", 0.01, "%"),
    ("ap_curvature [1/m]", 0.01, "%"), ("md_curvature [1/m]", 0.01, "%"), ("circ_curvature [1/m]", 0.01, "%"),
    ("waist_girth [m]", 0.009, "m"), ("hip_girth [m]", 0.009, "m"), ("waist_level [m]", 0.005, "m"),
    ("hip_level [m]", 0.005, "m"), ("waist_hip_ratio", 0.01, "%"), ("waist_height_ratio", 0.01, "%"),
    ("stature [m]", 0.004, "m"), ("body_volume [m^3]", 0.01, "%"), ("trunk_body_volume_ratio", 0.01, "%"),
]


def summary(path):
    with open(path, newline="") as f:
        return next(csv.DictReader(f))


def run_subject(soma, cache, results, build, pose, seed):
    _, gender, muscle, weight = build
    cmd = [soma, "run", os.path.join(ROOT, "pipelines", "trunk_robustness.yaml"), "--cache", cache, "--results", results, "--quiet",
           "--set", f"pose={pose}", "--set", f"gender={gender}", "--set", f"muscle={muscle}",
           "--set", f"weight={weight}", "--set", f"seed={seed}"]
    start = time.time()
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        return None, done.stderr.strip().splitlines()[-1] if done.stderr.strip() else f"exit {done.returncode}"
    folder = os.path.join(results, "trunk_robustness")
    return (summary(os.path.join(folder, "source.summary.csv")), summary(os.path.join(folder, "trunk.summary.csv")),
            time.time() - start), None


def fmt(value, unit):
    return f"{value * 1000:+.2f} mm" if unit == "m" else f"{value * 100:+.2f}%"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--soma", default=os.path.join(ROOT, "build", "release", "soma"), help="the soma binary (scripts/setup.sh builds build/release)")
    ap.add_argument("--cache", default=os.environ.get("SOMA_CACHE", ".soma-cache"))
    ap.add_argument("--report", help="default docs/studies/trunk_robustness.md; with --quick, trunk_robustness_quick.md (the full report stays)")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--note", default="", help="text added to the report under its introduction")
    a = ap.parse_args()
    a.report = a.report or ("trunk_robustness_quick.md" if a.quick else "docs/studies/trunk_robustness.md")
    if not os.access(a.soma, os.X_OK):
        print(f"{a.soma}: no soma binary there (build it with scripts/setup.sh, or pass --soma)", file=sys.stderr)
        return 2
    # Each subject keeps its scan seed in --quick, so the quick run is a part of the full one.
    subjects = [(b, p, 100 + i) for i, (b, p) in enumerate((b, p) for b in BUILDS for p in POSES)]
    if a.quick:
        subjects = [subjects[0], subjects[-1]]
    rows, flagged, failures, wall = [], [], [], 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for i, (build, pose, seed) in enumerate(subjects):
            got, error = run_subject(a.soma, a.cache, os.path.join(tmp, str(i)), build, pose, seed)
            label = f"{build[0]}, {pose}"
            if error:
                failures.append((label, error))
                print(f"{label}: FAILED {error}", file=sys.stderr)
                continue
            source, scan, seconds = got
            wall += seconds
            if scan.get("reliable") != "1" or source.get("reliable") != "1":
                flagged.append((label, source, scan))
            else:
                rows.append((label, source, scan))
            print(f"{label}: {seconds:.1f} s", file=sys.stderr)

    out = ["# Trunk descriptors on virtual scans against the source mesh", "",
           "Generated by `scripts/trunk_robustness.py`. Each MakeHuman build and posture is measured by "
           "`measure.trunk_profiles` (after `segment.body`) on its watertight source mesh and on a virtual scan of it "
           "(`acquire.virtual`: holes, noise, floor, outliers; `clean.scan`, `remesh.poisson` at 5 mm), "
           "pipeline `pipelines/trunk_robustness.yaml`. A difference is scan - source. Allowances: ISO 20685-1 "
           "by kind (4 mm breadths and heights, 5 mm depths and lengths, 9 mm large girths), 1% of the source's value for "
           "volumes and ratios (the issue's rule), also used here for areas and curvatures, which ISO 20685-1 does not list.",
           "", *([a.note, ""] if a.note else []), f"{len(rows) + len(flagged)} subjects measured, {len(failures)} failed; {wall:.0f} s wall for the runs. "
           f"{len(flagged)} flagged unreliable by segment.body or measure.trunk_profiles (listed below, with their "
           "reason) are left out of the table: the tool says their figures are not to be used.", "",
           "| descriptor | allowance | n | mean diff | mean abs diff | largest abs diff (subject) | outside |",
           "|---|---|---|---|---|---|---|"]
    outside_total, pairs_total = 0, 0
    per_subject = {label: [] for label, _, _ in rows}
    for column, allowance, unit in DESCRIPTORS:
        diffs = []
        for label, source, scan in rows:
            if not source.get(column) or not scan.get(column):
                continue
            s, t = float(source[column]), float(scan[column])
            d = t - s if unit == "m" else (t - s) / abs(s) if s else float("inf")
            diffs.append((d, label))
            if abs(d) > allowance:
                per_subject[label].append(f"{column.split(' ')[0]} {fmt(d, unit)}")
        if not diffs:
            continue
        outside = sum(abs(d) > allowance for d, _ in diffs)
        outside_total, pairs_total = outside_total + outside, pairs_total + len(diffs)
        worst = max(diffs, key=lambda x: abs(x[0]))
        mean = sum(d for d, _ in diffs) / len(diffs)
        mean_abs = sum(abs(d) for d, _ in diffs) / len(diffs)
        limit = f"{allowance * 1000:.0f} mm" if unit == "m" else f"{allowance * 100:.0f}%"
        out.append(f"| {column} | {limit} | {len(diffs)} | {fmt(mean, unit)} | {fmt(mean_abs, unit)[1:]} | "
                   f"{fmt(worst[0], unit)} ({worst[1]}) | {outside} of {len(diffs)} |")
    out += ["", f"**Outside the allowance: {outside_total} of {pairs_total} subject x descriptor pairs.**", "",
            "## Per subject", "", "| subject | outside the allowance |", "|---|---|"]
    for label, _, _ in rows:
        out.append(f"| {label} | {'; '.join(per_subject[label]) or 'none'} |")
    for label, source, scan in flagged:
        which = scan if scan.get("reliable") != "1" else source
        side = "scan" if which is scan else "source"
        out.append(f"| {label} | flagged unreliable on the {side}: {which.get('issues', '').strip() or 'no reason given'} |")
    for label, error in failures:
        out.append(f"| {label} | failed: {error} |")
    with open(a.report, "w") as f:
        f.write("\n".join(out) + "\n")
    print(f"{outside_total} of {pairs_total} pairs outside; report in {a.report}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
