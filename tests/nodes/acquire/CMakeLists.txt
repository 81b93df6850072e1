# acquire.* nodes: the virtual scan with its landmarks, scan files, the phantom.
soma_test(nodes_acquire_tests SOURCES test_acquire_nodes.cpp LINK soma_nodes)
