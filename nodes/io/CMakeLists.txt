# io.*: mesh files in and out.
soma_node_family(io SOURCES io_nodes.cpp LINK soma_io)
