#fit.* : the built - in parametric body fitted to a segmented scan; its landmarks carried onto the scan.
soma_node_family(
    fit SOURCES body_fit.cpp fit_nodes.cpp FAMILIES segment LINK soma_hw soma_geometry soma_io PRIVATE TBB::tbb)
