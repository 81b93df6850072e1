# apt.*: the area projection transform of a mesh, one scale or many.
soma_node_family(apt SOURCES apt_nodes.cpp LINK soma_vdb)
