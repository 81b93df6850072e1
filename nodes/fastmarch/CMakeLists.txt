# fastmarch.* and rsg.*: arrival times and minimal paths; radial symmetry graphs.
soma_node_family(fastmarch SOURCES fastmarch_nodes.cpp rsg_label.cpp LINK soma_vdb)
