# The default job. Until the virtual scanner (acquire.virtual) and the trunk-measurement nodes
# land, it runs the stages that exist on an analytic stand-in for a trunk: a capsule of the
# size of an adult torso. Each stage is real: mesh -> OpenVDB level set -> smoothing -> mesh.
pipeline: anthropometry
params: {voxel: 0.005}
nodes:
  scan:    {type: acquire.phantom, params: {shape: capsule, radius: 0.15, height: 0.6}}
  sdf:     {type: vdb.mesh_to_sdf, in: {mesh: scan.mesh}, params: {voxel: "${voxel}", half_width: 3}}
  smooth:  {type: vdb.filter, in: {grid: sdf.sdf}, params: {op: gaussian, width: 1}}
  surface: {type: vdb.sdf_to_mesh, in: {sdf: smooth.grid}}
outputs: [scan.mesh, smooth.grid, surface.mesh]
