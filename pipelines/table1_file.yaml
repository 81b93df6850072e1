# Table 1 on a scan file without a landmark file: the file route (units and up axis guessed unless
# given, cleaned, remeshed watertight, segmented), the built-in body template fitted to the
# segmented remesh (fit.body), skin markers found in the scan's gray levels named by the fitted
# landmarks, and each name no marker gives taken from segment.body's automatic landmarks, the
# segmented body (fingertips) or the fitted template, in that order (named.report says which).
# fit.body refuses a body its template cannot follow (skin residual RMS above fit.max_rms, 6 mm),
# naming the residual: then no Table 1 is given. To measure from landmarks a person placed, use
# pipelines/measure_file.yaml.
#   soma run pipelines/table1_file.yaml --set scan=my_scan.ply
#   soma run pipelines/table1_file.yaml --set scan=my_scan.ply units=mm up=-y subject=s01
pipeline: table1_file
params: {scan: scan.ply, units: auto, up: auto, groups: "", voxel: 0.005, subject: ""}
nodes:
  scan:     {type: acquire.file, params: {path: "${scan}", units: "${units}", up: "${up}", groups: "${groups}", subject: "${subject}"}}
  clean:    {type: clean.scan, in: {mesh: scan.mesh}, params: {subject: "${subject}"}}
  remesh:   {type: remesh.poisson, in: {mesh: clean.mesh}, params: {voxel: "${voxel}", subject: "${subject}"}}
  body:     {type: segment.body, in: {mesh: remesh.mesh, floor: clean.report}, params: {subject: "${subject}"}}
  fit:      {type: fit.body, in: {mesh: body.segments, frame: body.frame, automatic: body.landmarks}, params: {subject: "${subject}"}}
  markers:  {type: landmarks.markers, in: {mesh: scan.mesh}, params: {subject: "${subject}"}}
  named:    {type: landmarks.label, in: {markers: markers.markers, expected: fit.landmarks, automatic: body.landmarks,
                                          body: body.segments, fitted: fit.landmarks}, params: {subject: "${subject}"}}
  measured: {type: measure.standard, in: {mesh: body.segments, landmarks: named.landmarks}, params: {subject: "${subject}"}}
outputs: [measured.table, measured.details, named.landmarks, named.report, fit.quality, fit.parameters, fit.report, body.frame]
