# The default job on a scan file of your own: a scanner's export (PLY, OBJ, OFF, STL or XYZ) in
# its length unit and up axis (guessed from the body unless given), cleaned, remeshed watertight,
# segmented into head, trunk, arms and legs, and measured along the trunk axis, as pipelines/anthropometry.yaml does for the built-in
# virtual subject. The subject stands on the floor, facing anywhere; a floor patch may be there.
#   soma run pipelines/anthropometry_file.yaml --set scan=my_scan.ply            # units and up guessed (scan.frame says how)
#   soma run pipelines/anthropometry_file.yaml --set scan=my_scan.ply units=mm up=-y
#   soma run pipelines/anthropometry_file.yaml --set scan=base.obj units=dm up=y groups=body   # MakeHuman
#   soma run pipelines/anthropometry_file.yaml --set scan=my_scan.ply subject=s01 weight=72  # id in the tables, ABSI
# soma cohort runs it on every scan of a manifest (docs/cohort.md).
pipeline: anthropometry_file
params: {scan: scan.ply, units: auto, up: auto, groups: "", voxel: 0.005, step: 5, subject: "", weight: 0}
nodes:
  scan:   {type: acquire.file, params: {path: "${scan}", units: "${units}", up: "${up}", groups: "${groups}", subject: "${subject}"}}
  clean:  {type: clean.scan, in: {mesh: scan.mesh}, params: {subject: "${subject}"}}
  remesh: {type: remesh.poisson, in: {mesh: clean.mesh}, params: {voxel: "${voxel}", subject: "${subject}"}}
  body:   {type: segment.body, in: {mesh: remesh.mesh, floor: clean.report}, params: {subject: "${subject}"}}
  trunk:  {type: measure.trunk_profiles, in: {body: body.segments, frame: body.frame}, params: {step: "${step}", subject: "${subject}", weight: "${weight}"}}
  qc:     {type: measure.qc_page, in: {body: body.segments, frame: body.frame, summary: trunk.summary, quality: remesh.quality, plot: trunk.plot,
                                       scan: scan.frame}, params: {title: "a scan file"}}
outputs: [scan.frame, remesh.quality, trunk.summary, trunk.profile, trunk.plot, qc.page, body.segments, body.stick, body.landmarks, body.frame]
