# validate_tests: the harness with the truth standing in for the scan. The true landmarks are the
# "markers" and the source mesh the "scan", so every measured difference must be exactly 0.
pipeline: validate_self
params: {preset: female-average, pose: standard, seed: 7, resolution: 32, body_voxel: 0.008, remesh_voxel: 0.012}
nodes:
  scan:     {type: acquire.virtual, params: {preset: "${preset}", pose: "${pose}", seed: "${seed}", resolution: "${resolution}", voxel: "${body_voxel}"}}
  named:    {type: landmarks.label, in: {markers: scan.landmarks, expected: scan.landmarks}}
  measured: {type: measure.standard, in: {mesh: scan.truth, landmarks: named.landmarks}}
  truth:    {type: measure.standard, in: {mesh: scan.truth, landmarks: scan.landmarks}}
outputs: [measured.details, truth.details, named.report]
