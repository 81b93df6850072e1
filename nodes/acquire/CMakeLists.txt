# acquire.*: the virtual scanner and subjects, scan files, the analytic phantom.
soma_node_family(acquire SOURCES phantom_node.cpp acquire_nodes.cpp LINK soma_hw PRIVATE nlohmann_json::nlohmann_json)
