# rsg.*: radial symmetry graphs joining CASS points along maximal symmetry, pruned and labelled.
soma_node_family(rsg SOURCES rsg_label.cpp rsg_nodes.cpp FAMILIES fastmarch LINK soma_vdb)
