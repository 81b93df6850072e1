# The thesis's Experiment 1 (scripts/experiment1.py): one scan's Table 1 as each of three raters
# measures it twice (landmarks placed with each rater's error, written by the script), and the tape
# reference twice (the expert's landmarks on the source body). DIR holds what validate_subject.yaml
# exported for one scan (body.segments.ply, scan.truth.ply) and the landmark files.
#   soma run pipelines/experiment1_measure.yaml --set dir=DIR subject=s01
pipeline: experiment1_measure
params: {dir: ., subject: s01}
nodes:
  scan_mesh: {type: io.read_mesh, params: {path: "${dir}/body.segments.ply"}}
  source:    {type: io.read_mesh, params: {path: "${dir}/scan.truth.ply"}}
  marks_expert_1: {type: landmarks.file, params: {path: "${dir}/expert_1.csv", units: m}}
  expert_1:   {type: measure.standard, in: {mesh: scan_mesh.mesh, landmarks: marks_expert_1.landmarks}, params: {subject: "${subject}"}}
  marks_expert_2: {type: landmarks.file, params: {path: "${dir}/expert_2.csv", units: m}}
  expert_2:   {type: measure.standard, in: {mesh: scan_mesh.mesh, landmarks: marks_expert_2.landmarks}, params: {subject: "${subject}"}}
  marks_naive1_1: {type: landmarks.file, params: {path: "${dir}/naive1_1.csv", units: m}}
  naive1_1:   {type: measure.standard, in: {mesh: scan_mesh.mesh, landmarks: marks_naive1_1.landmarks}, params: {subject: "${subject}"}}
  marks_naive1_2: {type: landmarks.file, params: {path: "${dir}/naive1_2.csv", units: m}}
  naive1_2:   {type: measure.standard, in: {mesh: scan_mesh.mesh, landmarks: marks_naive1_2.landmarks}, params: {subject: "${subject}"}}
  marks_naive2_1: {type: landmarks.file, params: {path: "${dir}/naive2_1.csv", units: m}}
  naive2_1:   {type: measure.standard, in: {mesh: scan_mesh.mesh, landmarks: marks_naive2_1.landmarks}, params: {subject: "${subject}"}}
  marks_naive2_2: {type: landmarks.file, params: {path: "${dir}/naive2_2.csv", units: m}}
  naive2_2:   {type: measure.standard, in: {mesh: scan_mesh.mesh, landmarks: marks_naive2_2.landmarks}, params: {subject: "${subject}"}}
  marks_tape_1: {type: landmarks.file, params: {path: "${dir}/tape_1.csv", units: m}}
  tape_1:   {type: measure.standard, in: {mesh: source.mesh, landmarks: marks_tape_1.landmarks}, params: {subject: "${subject}"}}
  marks_tape_2: {type: landmarks.file, params: {path: "${dir}/tape_2.csv", units: m}}
  tape_2:   {type: measure.standard, in: {mesh: source.mesh, landmarks: marks_tape_2.landmarks}, params: {subject: "${subject}"}}
outputs: [expert_1.table, expert_2.table, naive1_1.table, naive1_2.table, naive2_1.table, naive2_2.table, tape_1.table, tape_2.table]
