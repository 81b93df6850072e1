#!/usr/bin/python3
"""SCAPE's one man in 74 poses (issues 26 and 27): segment.body's labels against the reference
pose's labels carried by vertex index, and the false alarms of the file route on the poses that
stand as a scan needs (ISO 20685-1: upright, both feet down, arms below the shoulders).

SCAPE's meshes share one vertex order (12,500 vertices; 71 of the 74). mesh000, the reference
pose, is segmented by pipelines/segment_file.yaml; its per-vertex labels are the truth of every
pose by index. A pose stands when, with those labels: its height is at least 95% of mesh000's
(no squat, lunge or bend), both legs reach within 3 cm of its lowest point (both feet down),
each arm's highest vertex lies below the trunk's highest (arms below the shoulders), and the
trunk's principal axis is within 15 degrees of vertical. On those poses the whole file route
(pipelines/anthropometry_file.yaml) runs. A flag or error there is a false alarm when the pose's
segmentation agrees with the truth (95% of the area or more), a true alarm otherwise. The
trunk's values have no truth across poses (the hip tape changes with the stance), so they are
reported against mesh000's, not judged.

Usage: scripts/scape_poses.py [--soma build/release/soma] [--out DIR] [--report docs/studies/scape_poses.md]
Needs numpy (Debian python3-numpy: hence /usr/bin/python3) and the SCAPE meshes ($SOMA_REAL_DATA or ~/.cache/somagraph/real; ../shared/data/real/README.md).
"""
import argparse, csv, math, os, shutil, subprocess, sys
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PARTS = {1: "head", 2: "trunk", 3: "arm_left", 4: "arm_right", 5: "leg_left", 6: "leg_right"}


def read_ply(path):
    """Vertices (n x 3), labels and vertex areas (a third of each adjacent triangle's, m^2) of a
    binary little-endian PLY that soma wrote (triangles as uchar-int lists)."""
    kinds = {"float": "<f4", "int": "<i4", "uchar": "u1", "double": "<f8"}
    props, element, count, faces = [], None, 0, 0
    with open(path, "rb") as f:
        while (line := f.readline().decode().strip()) != "end_header":
            words = line.split()
            if words[0] == "element":
                element = words[1]
                count = int(words[2]) if element == "vertex" else count
                faces = int(words[2]) if element == "face" else faces
            elif words[0] == "property" and element == "vertex":
                props.append((words[2], kinds[words[1]]))
        data = np.frombuffer(f.read(count * np.dtype(props).itemsize), dtype=props, count=count)
        tri = np.frombuffer(f.read(faces * 13), dtype=[("n", "u1"), ("i", "<i4", 3)], count=faces)["i"]
    p = np.stack([data["x"], data["y"], data["z"]], axis=1).astype(float)
    area = np.linalg.norm(np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]]), axis=1) / 2
    vertex_area = np.zeros(len(p))
    for k in range(3):
        np.add.at(vertex_area, tri[:, k], area / 3)
    return p, data["label"].copy(), vertex_area


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def last_line(done):
    """The run's error line (not a note that earlier results were moved aside), else its last."""
    lines = done.stderr.strip().splitlines()
    errors = [line for line in lines if line.startswith("error")]
    return errors[-1] if errors else lines[-1] if lines else f"exit {done.returncode}"


def stands(p, labels, height0):
    z = p[:, 2]
    height = z.max() - z.min()
    trunk = p[labels == 2]
    axis = np.linalg.svd(trunk - trunk.mean(axis=0), full_matrices=False)[2][0]
    tilt = math.degrees(math.acos(min(1.0, abs(axis[2]))))
    why = []
    if height < 0.95 * height0: why.append(f"height {height:.2f} m, {100 * height / height0:.0f}% of the reference")
    for leg in (5, 6):
        if z[labels == leg].min() > z.min() + 0.03: why.append(f"{PARTS[leg]} off the ground")
    for arm in (3, 4):
        if z[labels == arm].max() > trunk[:, 2].max(): why.append(f"{PARTS[arm]} above the shoulders")
    if tilt > 15: why.append(f"trunk {tilt:.0f} degrees from vertical")
    return not why, "; ".join(why)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--soma", default=os.path.join(ROOT, "build", "release", "soma"))
    ap.add_argument("--out", default="scape_poses")
    ap.add_argument("--report", default=os.path.join(ROOT, "docs", "studies", "scape_poses.md"))
    a = ap.parse_args()
    real = os.environ.get("SOMA_REAL_DATA", os.path.expanduser("~/.cache/somagraph/real"))
    meshes = os.path.join(real, "scape", "meshes")
    if not os.path.isdir(meshes):
        sys.exit(f"no SCAPE meshes in {meshes}: see ../shared/data/real/README.md")
    commit = run(["git", "-C", ROOT, "describe", "--always", "--dirty"]).stdout.strip()
    cache = os.path.join(a.out, "cache")
    shutil.rmtree(cache, ignore_errors=True)  # node versions key the cache, code does not: measure this build
    poses = sorted(f[:-4] for f in os.listdir(meshes) if f.endswith(".off"))
    seg = {}
    for pose in poses:
        res = os.path.join(a.out, "segment", pose)
        done = run([a.soma, "run", os.path.join(ROOT, "pipelines", "segment_file.yaml"), "--cache", cache, "--results", res,
                    "--quiet", "--set", f"scan={os.path.join(meshes, pose + '.off')}"])
        folder = os.path.join(res, "segment_file")
        if done.returncode != 0:
            seg[pose] = (None, None, last_line(done), None)
            continue
        with open(os.path.join(folder, "body.frame.csv"), newline="") as f:
            frame = next(csv.DictReader(f))
        p, labels, area = read_ply(os.path.join(folder, "body.segments.ply"))
        seg[pose] = (p, labels, frame, area)
    p0, truth, frame0, _ = seg["mesh000"]
    if p0 is None or frame0["reliable"] != "1":
        sys.exit("the reference pose mesh000 is not segmented reliably: no truth to carry")
    height0 = p0[:, 2].max() - p0[:, 2].min()
    rows = []
    for pose in poses:
        p, labels, frame, area = seg[pose]
        same = p is not None and len(p) == len(truth)
        row = {"pose": pose, "segmented": "yes" if p is not None else "no: " + frame, "agreement": "", "standing": "", "why": "",
               "route": "", "issues": "", "waist": "", "hip": "", "volume": "", "ap": "", "md": ""}
        if same:
            row["agreement"] = f"{100 * area[labels == truth].sum() / area.sum():.1f}"
        if same:
            ok, why = stands(p, truth, height0)
            row["standing"], row["why"] = ("yes" if ok else "no"), why
        rows.append(row)
    for row in rows:
        if row["standing"] != "yes":
            continue
        res = os.path.join(a.out, "route", row["pose"])
        done = run([a.soma, "run", os.path.join(ROOT, "pipelines", "anthropometry_file.yaml"), "--cache", cache, "--results", res,
                    "--quiet", "--set", f"scan={os.path.join(meshes, row['pose'] + '.off')}"])
        if done.returncode != 0:
            row["route"], row["issues"] = "error", last_line(done)
            continue
        with open(os.path.join(res, "anthropometry_file", "trunk.summary.csv"), newline="") as f:
            s = next(csv.DictReader(f))
        row["route"] = "reliable" if s["reliable"] == "1" else "flagged"
        row["issues"], row["waist"], row["hip"] = s["issues"], s["waist_girth [m]"], s["hip_girth [m]"]
        row["volume"], row["ap"], row["md"] = s["trunk_volume [m^3]"], s["ap_max [m]"], s["md_max [m]"]
    with open(os.path.join(a.out, "scape_poses.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    segmented = [r for r in rows if r["agreement"]]
    standing = [r for r in rows if r["standing"] == "yes"]
    ref = next(r for r in rows if r["pose"] == "mesh000")

    def right(r):
        return bool(r["agreement"]) and float(r["agreement"]) >= 95

    # One man: his trunk's largest AP and mean diameters cannot change by a tenth between standing
    # poses. A flag that withholds diameters that far off the reference's is a true alarm too.
    def diameters_right(r):
        return all(r[k] and abs(float(r[k]) / float(ref[k]) - 1) <= 0.1 for k in ("ap", "md"))

    def change(r, key):
        return f"{100 * (float(r[key]) / float(ref[key]) - 1):+.1f}%" if r[key] and ref[key] else ""

    flagged = [r for r in standing if r["route"] != "reliable"]
    alarms = [r for r in flagged if right(r) and diameters_right(r)]
    for r in flagged:
        r["route"] += " (false alarm)" if r in alarms else " (true alarm)"
    wrong = [r for r in standing if r["route"] == "reliable" and not (right(r) and diameters_right(r))]
    agree = sorted(float(r["agreement"]) for r in segmented)
    lines = [
        "# SCAPE's poses: segmentation by vertex index, and false alarms on the standing ones", "",
        f"`scripts/scape_poses.py` at commit {commit}. Truth: mesh000's segment.body labels carried to every pose by",
        "vertex index (SCAPE's meshes share one vertex order). They are our own segmentation of the reference pose",
        "(reliable, and right by eye on its QC page), so the agreement measures how far a pose's segmentation",
        "departs from the reference's, not from an independent labelling. Standing: height at least 95% of mesh000's, both",
        "legs within 3 cm of the lowest point, both arms below the trunk's top, trunk axis within 15 degrees of",
        "vertical.", "",
        f"- Segmented (pipelines/segment_file.yaml on the closed mesh as it is): {len(segmented)} of {len(rows)} poses;"
        f" area labelled as mesh000's labels say: median {np.median(agree):.1f}%, worst {agree[0]:.1f}%,"
        f" {sum(x >= 95 for x in agree)} of {len(agree)} poses at 95% or more.",
        f"- Standing poses: {len(standing)} ({', '.join(r['pose'] for r in standing)}).",
        f"- The file route on them: {len(standing) - len(flagged)} reliable ({len(wrong)} of them with a segmentation under 95% right"
        " or an AP or mean diameter more than 10% off mesh000's),"
        f" {len(flagged)} flagged or failed, of which **{len(alarms)} false alarms** ({100 * len(alarms) / max(1, len(standing)):.0f}% of"
        f" the standing poses; goal under 2%) and {len(flagged) - len(alarms)} true (segmentation under 95% right, or diameters"
        " more than 10% off).",
        "- Waist, hip and trunk volume against mesh000's: "
        + ", ".join(f"{r['pose']} {change(r, 'waist')} / {change(r, 'hip')} / {change(r, 'volume')}" for r in standing if r['waist'])
        + ".", "",
        "| pose | segmented | labels agree [% of area] | standing | why not | route | AP max [m] | mean diameter max [m] | waist [m] | hip [m] | trunk volume [m^3] | issues |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    lines += [f"| {r['pose']} | {r['segmented'][:60]} | {r['agreement']} | {r['standing']} | {r['why']} | {r['route']} | "
              f"{r['ap'][:5]} | {r['md'][:5]} | {r['waist'][:6]} | {r['hip'][:6]} | {r['volume'][:7]} | {r['issues'][:160].replace('|', '/')} |" for r in rows]
    with open(a.report, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines[6:10]), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
