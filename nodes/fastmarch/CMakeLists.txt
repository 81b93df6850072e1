# fastmarch.*: arrival times under a speed map and minimal paths to targets.
soma_node_family(fastmarch SOURCES fastmarch_nodes.cpp LINK soma_vdb)
