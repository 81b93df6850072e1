# One subject of the trunk-descriptor robustness study: the same body measured twice by
# the same tool, on its watertight source mesh and on a virtual scan of it (holes, noise, floor,
# outliers) cleaned and remeshed. scripts/trunk-robustness.sh runs it over MakeHuman builds and
# postures and reports how often a descriptor leaves its ISO 20685-1 allowance.
#   soma run pipelines/trunk_robustness.yaml --set gender=1 --set weight=1 --set pose=legs-touching
pipeline: trunk_robustness
params: {pose: rest, gender: 0, muscle: 0.5, weight: 0.5, seed: 7, voxel: 0.005}
nodes:
  scan:        {type: acquire.virtual, params: {subject: makehuman, pose: "${pose}", mh_gender: "${gender}", mh_muscle: "${muscle}", mh_weight: "${weight}", seed: "${seed}"}}
  clean:       {type: clean.scan, in: {mesh: scan.mesh}}
  remesh:      {type: remesh.poisson, in: {mesh: clean.mesh}, params: {voxel: "${voxel}"}}
  body:        {type: segment.body, in: {mesh: remesh.mesh, floor: clean.report}}
  trunk:       {type: measure.trunk_profiles, in: {body: body.segments, frame: body.frame}}
  source_body: {type: segment.body, in: {mesh: scan.truth}}
  source:      {type: measure.trunk_profiles, in: {body: source_body.segments, frame: source_body.frame}}
outputs: [trunk.summary, source.summary]
