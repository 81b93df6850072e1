# lines.*: vesselness and centerlines of tubular parts.
soma_node_family(lines SOURCES centerlines.cpp lines_nodes.cpp LINK soma_vdb)
