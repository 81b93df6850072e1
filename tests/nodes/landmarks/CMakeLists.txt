# Marker detection on virtual scans and landmark files.
soma_test(nodes_landmarks_tests SOURCES test_markers.cpp test_files.cpp LINK soma_nodes_landmarks soma_hw)
