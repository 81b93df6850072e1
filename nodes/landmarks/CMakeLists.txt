# landmarks.*: skin markers found in gray levels, named against expected positions; landmark files.
soma_node_family(landmarks SOURCES marker_detection.cpp landmark_sets.cpp landmarks_nodes.cpp
  FAMILIES measure LINK soma_geometry soma_io PRIVATE nlohmann_json::nlohmann_json)
