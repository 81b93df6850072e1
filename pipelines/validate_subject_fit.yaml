# One subject of `soma validate --landmarks fit`: as validate_subject.yaml, but no truth places or
# names a landmark: the built-in body template is fitted to the segmented remesh (fit.body) and
# its landmarks measure Table 1. The truth side is the same as validate_subject.yaml's.
#   soma run pipelines/validate_subject_fit.yaml --set preset=male-obese --set pose=arms-relaxed --set seed=3
pipeline: validate_subject_fit
params: {preset: female-average, pose: standard, seed: 7, resolution: 520, body_voxel: 0.004, remesh_voxel: 0.006}
nodes:
  scan:     {type: acquire.virtual, params: {preset: "${preset}", pose: "${pose}", seed: "${seed}", resolution: "${resolution}", voxel: "${body_voxel}"}}
  clean:    {type: clean.scan, in: {mesh: scan.mesh}}
  remesh:   {type: remesh.poisson, in: {mesh: clean.mesh}, params: {voxel: "${remesh_voxel}"}}
  body:     {type: segment.body, in: {mesh: remesh.mesh, floor: clean.report}}
  fit:      {type: fit.body, in: {mesh: body.segments, frame: body.frame, automatic: body.landmarks}}
  measured: {type: measure.standard, in: {mesh: body.segments, landmarks: fit.landmarks}}
  truth:    {type: measure.standard, in: {mesh: scan.truth, landmarks: scan.landmarks}}
outputs: [measured.details, truth.details, fit.report, fit.quality, fit.parameters]
