# vdb.* nodes through the engine.
soma_test(nodes_vdb_tests SOURCES test_vdb_nodes.cpp LINK soma_nodes)
