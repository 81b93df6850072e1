# validate_tests: the harness with a cheap "scan" that still differs from the truth: the same
# subject meshed at the remesh voxel instead of the body voxel (no scanner, no remeshing).
pipeline: validate_coarse
params: {preset: female-average, pose: standard, seed: 7, resolution: 32, body_voxel: 0.008, remesh_voxel: 0.012}
nodes:
  scan:     {type: acquire.virtual, params: {preset: "${preset}", pose: "${pose}", seed: "${seed}", resolution: "${resolution}", voxel: "${body_voxel}"}}
  coarse:   {type: acquire.virtual, params: {preset: "${preset}", pose: "${pose}", seed: "${seed}", resolution: "${resolution}", voxel: "${remesh_voxel}"}}
  named:    {type: landmarks.label, in: {markers: coarse.landmarks, expected: scan.landmarks}}
  measured: {type: measure.standard, in: {mesh: coarse.truth, landmarks: named.landmarks}}
  truth:    {type: measure.standard, in: {mesh: scan.truth, landmarks: scan.landmarks}}
outputs: [measured.details, truth.details, named.report]
