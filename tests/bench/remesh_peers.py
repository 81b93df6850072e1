"""Driver of remesh_peers.sh: runs each tool under /usr/bin/time -v, scores it, prints one table."""
import json, os, re, subprocess, sys

tool, work = sys.argv[1], sys.argv[2]
cleaned, truth = f"{work}/cleaned.ply", f"{work}/truth.ply"

with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "screened_poisson_filter.mlx")) as f:
    MLX = "<!DOCTYPE FilterScript>\n<FilterScript>\n" + f.read() + "</FilterScript>\n"
OPEN3D = """
import open3d as o3d, sys
m = o3d.io.read_triangle_mesh(sys.argv[1])
pc = o3d.geometry.PointCloud(m.vertices); pc.normals = m.vertex_normals
mesh, dens = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(pc, depth=10)
o3d.io.write_triangle_mesh(sys.argv[2], mesh)
"""

def timed(cmd):
    p = subprocess.run(["/usr/bin/time", "-v"] + cmd, capture_output=True, text=True)
    if p.returncode != 0:
        return None, None, p.stderr[-400:]
    wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", p.stderr)
    h, m, s = wall.groups()
    seconds = (int(h or 0) * 60 + int(m)) * 60 + float(s)
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1)) / 1024
    return seconds, rss, None

runs = [
    ("ours: remesh.poisson", [tool, "ours", "poisson", cleaned, f"{work}/ours_poisson.ply"], f"{work}/ours_poisson.ply"),
    ("ours: remesh.vdb", [tool, "ours", "vdb", cleaned, f"{work}/ours_vdb.ply"], f"{work}/ours_vdb.ply"),
]
with open(f"{work}/screened.mlx", "w") as f:
    f.write(MLX)
runs.append(("MeshLab 2020.09 screened Poisson (depth 10)",
             ["xvfb-run", "-a", "meshlabserver", "-i", cleaned, "-o", f"{work}/meshlab.ply", "-s", f"{work}/screened.mlx"], f"{work}/meshlab.ply"))
with open(f"{work}/open3d_poisson.py", "w") as f:
    f.write(OPEN3D)
runs.append(("Open3D 0.16 Poisson (depth 10)", ["/usr/bin/python3", f"{work}/open3d_poisson.py", cleaned, f"{work}/open3d.ply"],
             f"{work}/open3d.ply"))

env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
os.environ.update(env)
# Skin = result vertices within 4 mm of the scan (the nodes' `measured`), for every tool alike.
# "by area": each vertex weighted by the area it stands for (tessellation-independent); "by vertex":
# every vertex once (favours a tool that puts more vertices where it is more accurate).
print("| tool | time s | peak MB | skin by area: mean / p95 mm | skin by vertex: mean / p95 mm | skin max mm | filled mean mm (by area) | "
      "truth->result by area: mean / p95 mm | truth->result by vertex: mean mm | volume err % | components | genus | min angle deg |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for name, cmd, out in runs:
    seconds, rss, err = timed(cmd)
    if seconds is None:
        lines = [l for l in err.splitlines() if l.strip() and not l.startswith("\t") and "Command" not in l]
        print(f"| {name} | failed: {lines[-1] if lines else '?'} |")
        continue
    score = subprocess.run([tool, "compare", out, truth, cleaned], capture_output=True, text=True)
    if score.returncode != 0:
        print(f"| {name} | {seconds:.1f} | {rss:.0f} | scoring failed: {score.stderr.strip()} |")
        continue
    a = json.loads(score.stdout)
    print(f"| {name} | {seconds:.1f} | {rss:.0f} | {a['measured_to_truth_area_mean_mm']:.3f} / {a['measured_to_truth_area_p95_mm']:.3f} | "
          f"{a['measured_to_truth_mean_mm']:.3f} / {a['measured_to_truth_p95_mm']:.3f} | {a['measured_to_truth_max_mm']:.2f} | "
          f"{a['filled_to_truth_area_mean_mm']:.2f} | {a['truth_to_result_area_mean_mm']:.3f} / {a['truth_to_result_area_p95_mm']:.3f} | "
          f"{a['truth_to_result_mean_mm']:.3f} | {a['volume_error_percent']:+.2f} | {a['components']} | {a['genus']} | {a['min_angle_deg']:.1f} |",
          flush=True)
