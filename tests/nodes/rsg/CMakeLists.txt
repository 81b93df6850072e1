# rsg.label: labels carried from a template's radial symmetry graph to another shape's.
soma_test(nodes_rsg_tests SOURCES test_rsg_label.cpp LINK soma_nodes)
