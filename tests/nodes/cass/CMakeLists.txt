# CASS on analytic shapes, the Points value and the cass.* nodes end to end (with fastmarch.*,
# rsg.* and lines.* on the same capsule).
soma_test(nodes_cass_tests SOURCES test_cass.cpp test_cass_nodes.cpp LINK soma_nodes)
