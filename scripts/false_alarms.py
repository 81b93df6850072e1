#!/usr/bin/env python3
"""False alarms of the trunk route: how often a subject the route measures right is
flagged unreliable. Runs pipelines/anthropometry.yaml (the default job) on the validation
cohort's virtual subjects (`soma validate`'s presets, poses and seeds: s01-s06 the six built-in
presets, then ANSUR II draws, poses standard / arms-relaxed / legs-apart in turn) and counts
`reliable = 0` with its reasons. A virtual subject is a standing adult whose scan the route
measures within the ISO 20685-1 allowances (docs/studies/validation.md, docs/studies/trunk_robustness.md), so a
flag on it is a false alarm.

Usage: scripts/false_alarms.py [--soma build/release/soma] [--subjects 30] [--seed 1] [--out DIR]
       [--report docs/studies/false_alarms.md]
Cold: about 15 s per subject on 2 cores.
"""
import argparse, csv, os, shutil, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PRESETS = ["female-thin", "female-average", "female-obese", "male-athletic", "male-average", "male-obese"]
POSES = ["standard", "arms-relaxed", "legs-apart"]


def cohort(count, seed):
    """The subjects of measure::validationCohort (nodes/measure/validation.cpp)."""
    for i in range(count):
        preset = PRESETS[i] if i < len(PRESETS) else ("ansur-male" if i % 2 else "ansur-female")
        yield f"s{i + 1:02d}", preset, POSES[i % len(POSES)], seed * 1000 + i + 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--soma", default=os.path.join(ROOT, "build", "release", "soma"))
    ap.add_argument("--subjects", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="false_alarms")
    ap.add_argument("--report", default=os.path.join(ROOT, "docs", "studies", "false_alarms.md"))
    a = ap.parse_args()
    commit = subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty"], capture_output=True, text=True).stdout.strip()
    cache = os.path.join(a.out, "cache")
    shutil.rmtree(cache, ignore_errors=True)  # node versions key the cache, code does not: measure this build
    rows = []
    for sid, preset, pose, seed in cohort(a.subjects, a.seed):
        results = os.path.join(a.out, "results", sid)
        cmd = [a.soma, "run", os.path.join(ROOT, "pipelines", "anthropometry.yaml"), "--cache", cache, "--results", results, "--quiet",
               "--set", f"scan.preset={preset}", "--set", f"scan.pose={pose}", "--set", f"scan.seed={seed}"]
        start = time.time()
        done = subprocess.run(cmd, capture_output=True, text=True)
        seconds = time.time() - start
        if done.returncode != 0:
            last = done.stderr.strip().splitlines()[-1] if done.stderr.strip() else f"exit {done.returncode}"
            rows.append((sid, preset, pose, seed, "error", last, seconds))
        else:
            with open(os.path.join(results, "anthropometry", "trunk.summary.csv"), newline="") as f:
                s = next(csv.DictReader(f))
            rows.append((sid, preset, pose, seed, "reliable" if s["reliable"] == "1" else "flagged", s["issues"], seconds))
        print(f"{sid} {preset} {pose} seed {seed}: {rows[-1][4]} {rows[-1][5][:120]} ({seconds:.1f} s)", file=sys.stderr)
    with open(os.path.join(a.out, "false_alarms.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["subject", "preset", "pose", "seed", "outcome", "issues", "seconds"])
        w.writerows(rows)
    flagged = [r for r in rows if r[4] != "reliable"]
    lines = [
        "# False alarms of the trunk route on virtual subjects",
        "",
        f"`scripts/false_alarms.py --subjects {a.subjects} --seed {a.seed}` at commit {commit}: the default job",
        "(pipelines/anthropometry.yaml) on the validation cohort's subjects: standing adults in ISO 20685-1's",
        "posture or a common deviation from it, scans the route measures within the allowances",
        "(docs/studies/trunk_robustness.md, docs/studies/validation.md). A flag or error on one is a false alarm unless its",
        "values are wrong; the flagged are checked against their source by hand.",
        "",
        f"**{len(flagged)} of {len(rows)} flagged or failed ({100 * len(flagged) / max(1, len(rows)):.1f}%; goal under 2%).**",
        "",
        "| subject | preset | pose | seed | outcome | issues |",
        "|---|---|---|---|---|---|",
    ]
    lines += [f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[4]} | {r[5].replace('|', '/')} |" for r in rows]
    with open(a.report, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"{len(flagged)} of {len(rows)} flagged or failed; report {a.report}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
