# `soma validate` on stored subjects: measures again the meshes and landmarks that
# scripts/validate_export.sh wrote from an earlier run of validate_subject.yaml (truth mesh and
# landmarks, segmented remesh, named markers), so a change to measure.standard is validated on
# the same scans without scanning and remeshing again:
#   scripts/validate_export.sh docs/studies/validation.md /tmp/validate-export
#   soma validate --pipeline pipelines/validate_replay.yaml --set dir=/tmp/validate-export
pipeline: validate_replay
params: {subject: s01, dir: validate-export}
nodes:
  truth_mesh:  {type: io.read_mesh, params: {path: "${dir}/${subject}/validate_subject/scan.truth.ply"}}
  true_marks:  {type: landmarks.file, params: {path: "${dir}/${subject}/validate_subject/scan.landmarks.csv", units: m}}
  scan_mesh:   {type: io.read_mesh, params: {path: "${dir}/${subject}/validate_subject/body.segments.ply"}}
  scan_marks:  {type: landmarks.file, params: {path: "${dir}/${subject}/validate_subject/named.landmarks.csv", units: m}}
  measured:    {type: measure.standard, in: {mesh: scan_mesh.mesh, landmarks: scan_marks.landmarks}}
  truth:       {type: measure.standard, in: {mesh: truth_mesh.mesh, landmarks: true_marks.landmarks}}
outputs: [measured.details, truth.details]
