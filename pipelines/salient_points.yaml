# Salient points and radial symmetry graphs (issues 5 and 6) on the default job's built-in body:
# the multiscale area projection transform of its watertight source surface, the centres of
# approximate spherical symmetry (CASS), the radial symmetry graph joining them along maximal
# JMAPT, cleaned, and limb centerlines from the MAPT's vesselness. The stack is written as
# results/salient_points/apt.stack.vdb, which Blender and vdb_print open (docs/blender.md).
#   soma run pipelines/salient_points.yaml
#   soma run pipelines/salient_points.yaml --set voxel=0.015   # coarser and faster
pipeline: salient_points
params: {voxel: 0.01}
nodes:
  scan:    {type: acquire.virtual, params: {subject: builtin, preset: female-obese, pose: arms-relaxed, seed: 7}}
  apt:     {type: apt.multiscale, in: {mesh: scan.truth}, params: {voxel: "${voxel}", radii: {from: 0.03, to: 0.20, step: 0.01}}}
  cass:    {type: cass.extract, in: {mapt: apt.stack}, params: {max_points: 15}}
  rsg:     {type: rsg.build, in: {points: cass.points, stack: apt.stack}}
  cleaned: {type: rsg.clean, in: {graph: rsg.graph, points: cass.points}}
  vessels: {type: lines.vesselness, in: {mapt: apt.stack}}
  lines:   {type: lines.centerlines, in: {vesselness: vessels.vesselness, direction: vessels.direction}}
outputs: [apt.stack, cass.points, cleaned.graph, lines.lines]
