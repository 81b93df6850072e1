# io.*: mesh files in and out; the mesh file parameters acquire.file shares.
soma_node_family(io SOURCES io_nodes.cpp mesh_file_params.cpp LINK soma_io)
