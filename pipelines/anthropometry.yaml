# The default job: a virtual scan of the built-in body (holes, noise, floor, outliers),
# cleaned, remeshed watertight, segmented into head, trunk, arms and legs, and measured along the
# trunk axis: profile curves, the thesis's Table 1 descriptors and health indices.
#   soma run pipelines/anthropometry.yaml                      # cold, then warm from the cache
#   soma run pipelines/anthropometry.yaml --set trunk.step=10  # recomputes only `trunk`
pipeline: anthropometry
params: {voxel: 0.005, step: 5}
nodes:
  scan:   {type: acquire.virtual, params: {subject: builtin, preset: female-obese, pose: arms-relaxed, seed: 7}}
  clean:  {type: clean.scan, in: {mesh: scan.mesh}}
  remesh: {type: remesh.poisson, in: {mesh: clean.mesh}, params: {voxel: "${voxel}"}}   # swap: remesh.vdb (closes holes at their rims; docs/remesh.md)
  body:   {type: segment.body, in: {mesh: remesh.mesh, floor: clean.report}}
  trunk:  {type: measure.trunk_profiles, in: {body: body.segments, frame: body.frame}, params: {step: "${step}"}}
  qc:     {type: measure.qc_page, in: {body: body.segments, frame: body.frame, summary: trunk.summary, quality: remesh.quality, plot: trunk.plot},
           params: {title: "virtual scan of the built-in subject"}}   # no preset or seed here: --set scan.preset=... would make it lie
outputs: [trunk.summary, trunk.profile, trunk.plot, qc.page, body.segments, body.stick, body.landmarks, body.frame]
