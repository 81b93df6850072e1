# Centerlines of tubes from their vesselness, against the tubes' axes.
soma_test(nodes_lines_tests SOURCES test_centerlines.cpp LINK soma_nodes_lines soma_hw)
