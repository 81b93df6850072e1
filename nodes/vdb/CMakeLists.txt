# vdb.*: grids to and from meshes, grid files (the .vdb export Blender opens).
soma_node_family(vdb SOURCES vdb_nodes.cpp LINK soma_vdb)
