# One subject of `soma validate` (--landmarks markers-truth, the default): a virtual scan with skin
# markers, cleaned, remeshed watertight, segmented; the markers found in the scan's gray levels and
# named by the truth, stand-ins for the names no marker gives; Table 1
# measured on the scan side, and the truth by the same definitions on the watertight source mesh
# with the true landmarks.
#   soma run pipelines/validate_subject.yaml --set preset=male-obese --set pose=arms-relaxed --set seed=3
# `soma validate` runs it once per cohort subject with these parameters set.
pipeline: validate_subject
params: {preset: female-average, pose: standard, seed: 7, resolution: 520, body_voxel: 0.004, remesh_voxel: 0.006}
nodes:
  scan:     {type: acquire.virtual, params: {preset: "${preset}", pose: "${pose}", seed: "${seed}", resolution: "${resolution}", voxel: "${body_voxel}"}}
  clean:    {type: clean.scan, in: {mesh: scan.mesh}}
  remesh:   {type: remesh.poisson, in: {mesh: clean.mesh}, params: {voxel: "${remesh_voxel}"}}
  body:     {type: segment.body, in: {mesh: remesh.mesh, floor: clean.report}}
  markers:  {type: landmarks.markers, in: {mesh: scan.mesh}}     # the raw scan: clean.scan loses the dots on the shoulders
  fit:      {type: fit.body, in: {mesh: body.segments, frame: body.frame, automatic: body.landmarks}, params: {refused: empty}}
  # Names by the nearest true landmark (5 cm at most); what no marker gives (crotch, armpits and the top
  # of the head lie in scanner holes) comes from segment.body's automatic landmarks; fingertip dots the
  # heads miss (they face the floor) from the segmented body; the rest (an acromion dot on a flat
  # shoulder top no head saw) from the body template fitted to the scan.
  named:    {type: landmarks.label, in: {markers: markers.markers, expected: scan.landmarks, automatic: body.landmarks, body: body.segments,
                                         fitted: fit.landmarks}}
  measured: {type: measure.standard, in: {mesh: body.segments, landmarks: named.landmarks}}
  truth:    {type: measure.standard, in: {mesh: scan.truth, landmarks: scan.landmarks}}
outputs: [measured.details, truth.details, named.report, markers.report]
