# hw_tests: the built-in body, the virtual scanner and the devices; the MakeHuman and SMPL tests
# read ../shared/data and skip when it is absent.
add_executable(hw_tests test_body.cpp test_body_landmarks.cpp test_scanner.cpp test_shared_subjects.cpp test_makehuman_pose.cpp
  test_scan_export.cpp)
target_link_libraries(hw_tests PRIVATE soma_hw soma_nodes_clean GTest::gtest_main)
get_filename_component(_soma_hw_shared "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
target_compile_definitions(hw_tests PRIVATE SOMA_SHARED_DATA="${_soma_hw_shared}")
gtest_discover_tests(hw_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The acquire nodes and the Landmarks value need the node library; the scan defects test cleans with soma_nodes_clean.
add_executable(hw_nodes_tests test_acquire_nodes.cpp test_scan_defects.cpp test_file_frame.cpp)
target_link_libraries(hw_nodes_tests PRIVATE soma_nodes GTest::gtest_main)
target_compile_definitions(hw_nodes_tests PRIVATE SOMA_SHARED_DATA="${_soma_hw_shared}")
gtest_discover_tests(hw_nodes_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
