# Segmentation of a closed body mesh from a file (no cleaning, no remesh): head, trunk, arms and
# legs, the trunk frame and a QC page with the parts drawn from the front and the side.
#   soma run pipelines/segment_file.yaml --set scan=body.off       # units and up axis guessed
pipeline: segment_file
params: {scan: body.ply, units: auto, up: auto}
nodes:
  scan: {type: acquire.file, params: {path: "${scan}", units: "${units}", up: "${up}"}}
  body: {type: segment.body, in: {mesh: scan.mesh}}
  qc:   {type: measure.qc_page, in: {body: body.segments, frame: body.frame, scan: scan.frame}, params: {title: "a body mesh file"}}
outputs: [body.segments, body.frame, body.landmarks, qc.page]
