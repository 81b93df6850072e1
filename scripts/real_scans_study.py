#!/usr/bin/env python3
"""The file route on scans that look like the real world: issue "Real scans in", docs/studies/real_scans.md.

Every input goes through `soma run pipelines/anthropometry_file.yaml --set scan=FILE` with the
units and up axis left to be guessed. Inputs, by kind:
  scape        SCAPE's 74 poses as they are (closed, 12.5k vertices, x up, metres)
  scape-export SCAPE poses exported as scanner software does (soma export-scan): holes up to
               20 cm across, unwelded patches with gaps along their seams, some wound inward,
               no normals, in another unit and up axis
  shrec        the 20 humans of SHREC'07 as they are (several modellers, poses up to sitting)
  shrec-export the same, exported
  virtual      the virtual scanner's scans (soma scan: open, noisy, with a floor)
  virtual-export those scans exported (patches wound inward, another frame)
The truth of an export is its source's own result: an export that succeeds marked reliable but
moves the waist girth, hip girth, stature or body volume by more than 3% from its source's
reliable result is a wrong result marked reliable. Each remesh is checked against the goals:
skin within 1 mm mean and 3 mm p95 both ways, no fill farther from the scan than its largest hole.

    scripts/real_scans_study.py --soma build/release/soma --out study/real_scans [--quick]

--quick takes a sample (every 8th SCAPE pose, 4 SHREC humans, 2 virtual scans), for CI.
Writes OUT/real_scans.csv (one row per input) and OUT/real_scans.md (the table and the counts).
"""

import argparse
import csv
import json
import os
import random
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PIPELINE = os.path.join(HERE, "..", "pipelines", "anthropometry_file.yaml")
FIGURES = ["waist_girth", "hip_girth", "stature", "body_volume"]
FRAMES = [("y", "mm"), ("-z", "cm"), ("x", "m"), ("z", "mm"), ("-y", "m"), ("-x", "mm")]


def real_data_dir(given):
    for d in [given, os.environ.get("SOMA_REAL_DATA"), os.path.expanduser("~/.cache/somagraph/real")]:
        if d and os.path.isdir(os.path.join(d, "scape")):
            return d
    return None


def read_one_row(path):
    if not os.path.exists(path):
        return {}
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        return {}
    return {h.split(" [")[0]: v for h, v in zip(rows[0], rows[1])}


def run(soma, name, scan, out, env, extra=()):
    """One input through the file route (`extra`: more --set NAME=VALUE); its figures as a row."""
    work = os.path.join(out, "runs", name)
    os.makedirs(work, exist_ok=True)
    start = time.time()
    p = subprocess.run([soma, "run", PIPELINE, "--cache", os.path.join(out, "cache"), "--set", "scan=" + os.path.abspath(scan)] +
                       list(extra), cwd=work, capture_output=True, text=True, env=env)
    row = {"input": name, "seconds": round(time.time() - start, 2), "rc": p.returncode}
    errors = [l for l in p.stderr.splitlines() if l.startswith("error:")]
    row["error"] = errors[-1][len("error: "):] if errors and p.returncode else ""
    results = os.path.join(work, "results", "anthropometry_file")
    summary = read_one_row(os.path.join(results, "trunk.summary.csv"))
    quality = read_one_row(os.path.join(results, "remesh.quality.csv"))
    frame = read_one_row(os.path.join(results, "scan.frame.csv"))
    for k in FIGURES + ["reliable", "issues"]:
        row[k] = summary.get(k, "")
    for k in ["skin_to_surface_mean", "skin_to_surface_p95", "surface_to_skin_mean", "surface_to_skin_p95", "farthest_fill",
              "largest_hole", "fill_area"]:
        row[k] = quality.get(k, "")
    row["units"], row["up"] = frame.get("units", ""), frame.get("up", "")
    return row


def export(soma, source, target, args):
    subprocess.run([soma, "export-scan", source, target] + args, check=True, capture_output=True)


def build_inputs(soma, real, out, quick, seed):
    rng = random.Random(seed)
    inputs = []  # (name, kind, file, source name or None, declared frame or None)
    made = os.path.join(out, "inputs")
    os.makedirs(made, exist_ok=True)
    if real:
        poses = range(0, 74, 8) if quick else range(74)
        for i in poses:
            src = os.path.join(real, "scape", "meshes", "mesh%03d.off" % i)
            inputs.append(("scape%03d" % i, "scape", src, None, ("x", "m")))
        for n, i in enumerate(list(poses)[:: (1 if quick else 3)]):
            up, units = FRAMES[n % len(FRAMES)]
            f = os.path.join(made, "scape%03d_export.%s" % (i, "obj" if n % 2 else "ply"))
            export(soma, os.path.join(real, "scape", "meshes", "mesh%03d.off" % i), f,
                   ["--in-up", "x", "--holes", str(rng.randint(4, 16)), "--hole-min", "0.01", "--hole-max", "0.2", "--patches",
                    str(rng.randint(4, 20)), "--flip", "%.2f" % rng.uniform(0.1, 0.5), "--seam-gaps", "--up", up, "--units", units,
                    "--seed", str(rng.randint(1, 10 ** 6))])
            inputs.append(("scape%03d_export" % i, "scape-export", f, "scape%03d" % i, (up, units)))
        humans = [1, 6, 11, 16] if quick else range(1, 21)
        for i in humans:
            inputs.append(("shrec%02d" % i, "shrec", os.path.join(real, "shrec07", "meshes", "%d.off" % i), None, None))
        for n, i in enumerate(list(humans)[:: (1 if quick else 2)]):
            up, units = FRAMES[(n + 3) % len(FRAMES)]
            f = os.path.join(made, "shrec%02d_export.ply" % i)
            # SHREC's own up axis is not declared: the export keeps the file's axes and changes the unit.
            export(soma, os.path.join(real, "shrec07", "meshes", "%d.off" % i), f,
                   ["--holes", str(rng.randint(4, 12)), "--hole-min", "0.01", "--hole-max", "0.15", "--patches",
                    str(rng.randint(4, 16)), "--flip", "%.2f" % rng.uniform(0.1, 0.5), "--seam-gaps", "--units", units,
                    "--seed", str(rng.randint(1, 10 ** 6))])
            inputs.append(("shrec%02d_export" % i, "shrec-export", f, "shrec%02d" % i, None))
    scans = [("female-average", "standard"), ("male-obese", "arms-relaxed"), ("female-obese", "legs-apart"),
             ("male-athletic", "standard"), ("female-thin", "arms-relaxed"), ("male-average", "legs-touching")]
    for n, (preset, pose) in enumerate(scans[:2] if quick else scans):
        d = os.path.join(made, "virtual_%s_%s" % (preset, pose))
        subprocess.run([soma, "scan", "--preset", preset, "--pose", pose, "--seed", str(n + 1), "--out", d], check=True,
                       capture_output=True)
        name = "virtual_%s_%s" % (preset, pose)
        inputs.append((name, "virtual", os.path.join(d, "scan.ply"), None, ("z", "m")))
        up, units = FRAMES[n % len(FRAMES)]
        f = os.path.join(made, name + "_export.ply")
        export(soma, os.path.join(d, "scan.ply"), f, ["--patches", str(rng.randint(4, 12)), "--flip", "0.3", "--up", up,
                                                      "--units", units, "--seed", str(rng.randint(1, 10 ** 6))])
        inputs.append((name + "_export", "virtual-export", f, name, (up, units)))
    return inputs


def number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def judge(row, source, declared):
    """Adds 'frame_ok', 'fidelity_ok', 'wrong_reliable' (and why) to a row."""
    row["frame_ok"] = "" if not declared or row["rc"] else int((row["up"], row["units"]) == declared)
    q = [number(row[k]) for k in ["skin_to_surface_mean", "skin_to_surface_p95", "surface_to_skin_mean", "surface_to_skin_p95"]]
    fill, hole = number(row["farthest_fill"]), number(row["largest_hole"])
    if None in q or fill is None:
        row["fidelity_ok"] = ""
    else:
        row["fidelity_ok"] = int(q[0] <= 1e-3 and q[2] <= 1e-3 and q[1] <= 3e-3 and q[3] <= 3e-3 and fill <= max(hole or 0, 0.01))
    row["wrong_reliable"], row["why"] = 0, ""
    if row["reliable"] != "1" or not source or source.get("reliable") != "1":
        return
    moved = []
    for k in FIGURES:
        a, b = number(row[k]), number(source[k])
        if a is not None and b:
            if abs(a - b) / b > 0.03:
                moved.append("%s %.4g vs %.4g" % (k, a, b))
    if moved:
        row["wrong_reliable"], row["why"] = 1, "; ".join(moved)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--soma", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--real", default=None, help="SCAPE/SHREC folder (default $SOMA_REAL_DATA or ~/.cache/somagraph/real)")
    p.add_argument("--quick", action="store_true")
    p.add_argument("--seed", type=int, default=26)
    a = p.parse_args()
    soma = os.path.abspath(a.soma)
    real = real_data_dir(a.real)
    if not real:
        print("real meshes absent: SCAPE and SHREC'07 left out (../shared/data/real/README.md)", file=sys.stderr)
    os.makedirs(a.out, exist_ok=True)
    for stale in ("cache", "runs"):  # every run computes afresh: a cached result would measure an older build
        shutil.rmtree(os.path.join(a.out, stale), ignore_errors=True)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    inputs = build_inputs(soma, real, a.out, a.quick, a.seed)
    rows, by_name = [], {}
    for name, kind, f, source, declared in inputs:
        row = run(soma, name, f, a.out, env)
        row["kind"] = kind
        judge(row, by_name.get(source), declared)
        rows.append(row)
        by_name[name] = row
        print("%-32s %-14s rc %d reliable %-1s waist %-7s %s" % (name, kind, row["rc"], row["reliable"], row["waist_girth"],
                                                             row["error"][:90] or row["issues"][:90]), flush=True)
    keys = ["input", "kind", "rc", "seconds", "units", "up", "frame_ok", "reliable", "wrong_reliable", "why"] + FIGURES + \
           ["skin_to_surface_mean", "skin_to_surface_p95", "surface_to_skin_mean", "surface_to_skin_p95", "farthest_fill",
            "largest_hole", "fill_area", "fidelity_ok", "issues", "error"]
    with open(os.path.join(a.out, "real_scans.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    kinds = sorted({r["kind"] for r in rows})
    lines = ["| kind | inputs | succeeded | reliable | failed (clear error) | frame guessed right | fidelity goals met | wrong but reliable |",
             "|---|---|---|---|---|---|---|---|"]
    for k in kinds + ["all"]:
        rs = [r for r in rows if k == "all" or r["kind"] == k]
        ok = [r for r in rs if r["rc"] == 0]
        framed = [r for r in rs if r["frame_ok"] != ""]
        fid = [r for r in ok if r["fidelity_ok"] != ""]
        lines.append("| %s | %d | %d | %d | %d | %s | %d/%d | %d |" % (
            k, len(rs), len(ok), sum(r["reliable"] == "1" for r in ok), len(rs) - len(ok),
            "%d/%d" % (sum(r["frame_ok"] == 1 for r in framed), len(framed)) if framed else "-",
            sum(r["fidelity_ok"] == 1 for r in fid), len(fid), sum(r["wrong_reliable"] for r in rs)))
    table = ["| input | rc | frame | reliable | waist m | hip m | volume m^3 | skin->surf mean/p95 mm | surf->skin mean/p95 mm | farthest fill / largest hole mm | note |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    mm = lambda v: "%.2f" % (1e3 * number(v)) if number(v) is not None else "-"
    for r in rows:
        note = r["why"] or r["error"] or r["issues"]
        table.append("| %s | %d | %s %s | %s | %s | %s | %s | %s/%s | %s/%s | %s/%s | %s |" % (
            r["input"], r["rc"], r["up"], r["units"], r["reliable"], r["waist_girth"], r["hip_girth"], r["body_volume"],
            mm(r["skin_to_surface_mean"]), mm(r["skin_to_surface_p95"]), mm(r["surface_to_skin_mean"]),
            mm(r["surface_to_skin_p95"]), mm(r["farthest_fill"]), mm(r["largest_hole"]), note.replace("|", "/")[:160]))
    with open(os.path.join(a.out, "real_scans.md"), "w") as f:
        f.write("\n".join(lines) + "\n\n" + "\n".join(table) + "\n")
    print("\n".join(lines))
    return 1 if any(r["wrong_reliable"] for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
