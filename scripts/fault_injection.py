#!/usr/bin/env python3
"""Bad and odd inputs through the file route: each must end in a clear error or a flagged
result (issue "Trust", part 4). The figure is the count of results marked reliable that are wrong.

Inputs (with the real meshes of ../shared/data/real/ where unpacked; the rest are made here):
wrong unit or up axis declared, upper body only, legs only, a lying body declared z up, two bodies
in one file, a body scaled by 10 (declared metres), flipped winding, the non-human meshes of
SHREC'07 (two of each of its 19 other classes), random blobs, an empty file, one triangle.
A reliable result is right only where the input still is the whole standing body (flipped
winding; scaled by 10 with the unit guessed) and then only within 3% of its source's figures.

    scripts/fault_injection.py --soma build/release/soma --out study/faults [--quick] [--no-real]

--quick (the test suite's FaultInjection.QuickSet): a coarser virtual scan, one cut of it, one
blob, no lying body, one mesh of each SHREC'07 class; --no-real leaves SCAPE and SHREC'07 out even where they are unpacked.
"""

import argparse
import csv
import math
import os
import random
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from real_scans_study import FIGURES, export, number, real_data_dir, run  # noqa: E402


def read_off(path):
    with open(path) as f:
        words = f.read().split()
    if words[0] in ("OFF", "NOFF"):
        stride = 6 if words[0] == "NOFF" else 3
        words = words[1:]
    nv, nf = int(words[0]), int(words[1])
    at = 3
    v = [tuple(float(x) for x in words[at + i * stride: at + i * stride + 3]) for i in range(nv)]
    at += nv * stride
    faces = []
    for _ in range(nf):
        k = int(words[at])
        faces.append(tuple(int(x) for x in words[at + 1: at + 1 + k]))
        at += 1 + k
    return v, faces


def write_obj(path, parts):
    """parts: [(vertices, faces)] written as one OBJ (indices shifted)."""
    with open(path, "w") as f:
        base = 0
        for v, faces in parts:
            for p in v:
                f.write("v %.6f %.6f %.6f\n" % p)
            for t in faces:
                f.write("f " + " ".join(str(i + 1 + base) for i in t) + "\n")
            base += len(v)


def blob(rng, n=40, radius=0.6):
    """A lumpy closed sphere (UV grid), radius in metres."""
    bumps = [(rng.uniform(0, math.pi), rng.uniform(0, 2 * math.pi), rng.uniform(-0.3, 0.5)) for _ in range(6)]
    v, faces = [], []
    for i in range(n + 1):
        th = math.pi * i / n
        for j in range(2 * n):
            ph = 2 * math.pi * j / (2 * n)
            r = radius * (1 + sum(a * math.exp(-((th - t) ** 2 + (ph - p) ** 2) * 4) for t, p, a in bumps))
            v.append((r * math.sin(th) * math.cos(ph), r * math.sin(th) * math.sin(ph), r * math.cos(th) + radius * 1.5))
    for i in range(n):
        for j in range(2 * n):
            a, b = i * 2 * n + j, i * 2 * n + (j + 1) % (2 * n)
            c, d = a + 2 * n, b + 2 * n
            faces += [(a, c, b), (b, c, d)]
    return v, faces


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--soma", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--real", default=None)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--no-real", action="store_true")
    a = p.parse_args()
    soma, out = os.path.abspath(a.soma), a.out
    for stale in ("cache", "runs"):  # every run computes afresh: a cached result would test an older build
        shutil.rmtree(os.path.join(out, stale), ignore_errors=True)
    made = os.path.join(out, "inputs")
    os.makedirs(made, exist_ok=True)
    rng = random.Random(27)
    real = None if a.no_real else real_data_dir(a.real)
    env = dict(os.environ)
    cases = []  # (name, file, extra --set, source name whose figures a reliable result must match, or None: never reliable)

    # A standing body of our own, always available: the virtual scanner's female subject.
    vdir = os.path.join(made, "virtual")
    subprocess.run([soma, "scan", "--preset", "female-average", "--pose", "standard", "--seed", "5", "--out", vdir] +
                   (["--resolution", "200"] if a.quick else []), check=True, capture_output=True)
    vscan = os.path.join(vdir, "scan.ply")
    cases.append(("virtual_source", vscan, [], "self"))
    cases.append(("virtual_declared_mm", vscan, ["units=mm"], None))
    cases.append(("virtual_declared_up_y", vscan, ["up=y"], None))
    if not a.quick:
        cases.append(("virtual_declared_up_-z", vscan, ["up=-z"], None))
    for name, band in [("upper_body", ("0.45", "1")), ("legs_only", ("0", "0.5")), ("head_and_chest", ("0.7", "1"))][: 1 if a.quick else 3]:
        f = os.path.join(made, "virtual_%s.ply" % name)
        export(soma, vscan, f, ["--keep-heights"] + list(band))
        cases.append(("virtual_" + name, f, [], None))
    if not a.quick:
        f = os.path.join(made, "virtual_lying.ply")
        export(soma, vscan, f, ["--up", "y"])  # the body along the file's y ...
        cases.append(("virtual_lying_declared_z", f, ["up=z"], None))  # ... declared z up: lying
    f = os.path.join(made, "virtual_flipped.ply")
    export(soma, vscan, f, ["--patches", "1", "--flip", "1"])
    cases.append(("virtual_flipped_winding", f, [], "virtual_source"))

    if real:
        scape = lambda i: os.path.join(real, "scape", "meshes", "mesh%03d.off" % i)
        cases.append(("scape000_source", scape(0), [], "self"))
        v, faces = read_off(scape(0))
        f = os.path.join(made, "scape_two_bodies.obj")
        write_obj(f, [(v, faces), ([(x, y + 0.9, z) for x, y, z in v], faces)])
        cases.append(("scape_two_bodies", f, [], None))
        f = os.path.join(made, "scape_two_bodies_touching.obj")
        write_obj(f, [(v, faces), ([(x, y + 0.45, z) for x, y, z in v], faces)])
        cases.append(("scape_two_bodies_close", f, [], None))
        f = os.path.join(made, "scape_scaled_10.obj")
        write_obj(f, [([(10 * x, 10 * y, 10 * z) for x, y, z in v], faces)])
        cases.append(("scape_scaled_10_declared_m", f, ["units=m"], None))
        cases.append(("scape_scaled_10_units_guessed", f, [], "scape000_source"))
        f = os.path.join(made, "scape_flipped.obj")
        write_obj(f, [(v, [(t[0], t[2], t[1]) for t in faces])])
        cases.append(("scape_flipped_winding", f, [], "scape000_source"))
        for name, band in [("upper_body", ("0.45", "1")), ("legs_only", ("0", "0.5"))]:
            f = os.path.join(made, "scape_%s.ply" % name)
            export(soma, scape(0), f, ["--in-up", "x", "--keep-heights"] + list(band))
            cases.append(("scape_" + name, f, [], None))
        cases.append(("scape000_declared_up_z", scape(0), ["up=z"], None))
        cases.append(("scape000_declared_mm", scape(0), ["units=mm"], None))
        with open(os.path.join(real, "shrec07", "classes.csv")) as fc:
            classes = {}
            for r in csv.DictReader(fc):
                classes.setdefault(r["class"], []).append(int(r["id"]))
        for cls in sorted(classes):
            if cls == "human":
                continue
            for i in classes[cls][: (1 if a.quick else 2)]:
                cases.append(("shrec_%s_%d" % (cls, i), os.path.join(real, "shrec07", "meshes", "%d.off" % i), [], None))
    for k in range(1 if a.quick else 4):
        f = os.path.join(made, "blob%d.obj" % k)
        write_obj(f, [blob(rng, radius=rng.uniform(0.3, 0.8))])
        cases.append(("random_blob%d" % k, f, [], None))
    f = os.path.join(made, "empty.ply")
    open(f, "w").close()
    cases.append(("empty_file", f, [], None))
    f = os.path.join(made, "one_triangle.obj")
    write_obj(f, [([(0, 0, 0), (1, 0, 0), (0, 1.7, 0)], [(0, 1, 2)])])
    cases.append(("one_triangle", f, [], None))

    rows, by_name = [], {}
    for name, f, extra, source in cases:
        row = run(soma, name, f, out, env, ["%s" % e for e in extra])
        row["set"] = " ".join(extra)
        if row["rc"]:
            row["outcome"] = "error" if row["error"] else "error without message"
        else:
            row["outcome"] = "reliable" if row["reliable"] == "1" else "flagged"
        row["wrong_reliable"] = 0
        if row["outcome"] == "reliable" and source != "self":
            ref = by_name.get(source)
            moved = [k for k in FIGURES if ref and number(row[k]) is not None and number(ref[k]) and
                     abs(number(row[k]) - number(ref[k])) / number(ref[k]) > 0.03]
            row["wrong_reliable"] = int(source is None or not ref or bool(moved))
        rows.append(row)
        by_name[name] = row
        print("%-34s %-8s %-22s %s" % (name, row["outcome"], row["set"], (row["error"] or row["issues"])[:110]), flush=True)
    with open(os.path.join(out, "faults.csv"), "w", newline="") as fo:
        keys = ["input", "set", "outcome", "wrong_reliable", "rc", "reliable"] + FIGURES + ["issues", "error"]
        w = csv.DictWriter(fo, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    counts = {o: sum(r["outcome"] == o for r in rows) for o in ["error", "flagged", "reliable", "error without message"]}
    wrong = sum(r["wrong_reliable"] for r in rows)
    print("%d inputs: %d clear errors, %d flagged, %d reliable (%d of them wrong), %d errors without a message" % (
        len(rows), counts["error"], counts["flagged"], counts["reliable"], wrong, counts["error without message"]))
    return 1 if wrong or counts["error without message"] else 0


if __name__ == "__main__":
    sys.exit(main())
