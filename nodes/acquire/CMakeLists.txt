# acquire.*: the virtual scanner and subjects, scan files, the analytic phantom. acquire.file
# declares and reads its file parameters as io.read_mesh does (nodes/io/mesh_file_params.h).
soma_node_family(acquire SOURCES phantom_node.cpp acquire_nodes.cpp FAMILIES io LINK soma_hw PRIVATE nlohmann_json::nlohmann_json)
