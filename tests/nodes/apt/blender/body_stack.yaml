# The Blender round trip's input (tests/apt/blender/blender_round_trip.cmake): a small MAPT stack
# of the built-in body (coarse on purpose, so it takes seconds under ASan), its salient points
# and their cleaned radial symmetry graph, written where soma_blender.py reads them.
pipeline: blender_body
nodes:
  scan:   {type: acquire.virtual, params: {subject: builtin, voxel: 0.02, resolution: 16, columns: 1, heads_per_column: 1}}
  mapt:   {type: apt.multiscale, in: {mesh: scan.truth}, params: {voxel: 0.02, radii: [0.04, 0.07, 0.10, 0.13]}}
  cass:   {type: cass.extract, in: {mapt: mapt.stack}}
  rsg:    {type: rsg.build, in: {points: cass.points, stack: mapt.stack}}
  graph:  {type: rsg.clean, in: {graph: rsg.graph, points: cass.points}}
  export: {type: vdb.export, in: {stack: mapt.stack}, params: {path: body_mapt.vdb}}
outputs: [export, scan.truth, cass.points, graph.graph]
