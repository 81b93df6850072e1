# One subject of `soma validate --landmarks markers-fit`: as validate_subject.yaml, but the markers
# found in the scan's gray levels are named by the landmarks of the body template fitted to the
# segmented remesh (fit.body), not by the truth; a name no marker gives falls back on segment.body's
# automatic landmarks, the segmented body (fingertips), then the fitted template.
#   soma run pipelines/validate_subject_markers_fit.yaml --set preset=male-obese --set pose=arms-relaxed
pipeline: validate_subject_markers_fit
params: {preset: female-average, pose: standard, seed: 7, resolution: 520, body_voxel: 0.004, remesh_voxel: 0.006}
nodes:
  scan:     {type: acquire.virtual, params: {preset: "${preset}", pose: "${pose}", seed: "${seed}", resolution: "${resolution}", voxel: "${body_voxel}"}}
  clean:    {type: clean.scan, in: {mesh: scan.mesh}}
  remesh:   {type: remesh.poisson, in: {mesh: clean.mesh}, params: {voxel: "${remesh_voxel}"}}
  body:     {type: segment.body, in: {mesh: remesh.mesh, floor: clean.report}}
  fit:      {type: fit.body, in: {mesh: body.segments, frame: body.frame, automatic: body.landmarks}}
  markers:  {type: landmarks.markers, in: {mesh: scan.mesh}}
  named:    {type: landmarks.label, in: {markers: markers.markers, expected: fit.landmarks, automatic: body.landmarks, body: body.segments, fitted: fit.landmarks}}
  measured: {type: measure.standard, in: {mesh: body.segments, landmarks: named.landmarks}}
  truth:    {type: measure.standard, in: {mesh: scan.truth, landmarks: scan.landmarks}}
outputs: [measured.details, truth.details, named.report, markers.report, fit.quality]
