# landmarks_tests: marker detection on virtual scans, landmark files, measurement kinds against
# analytic phantoms, measure.standard on the virtual subject's truth.
add_executable(landmarks_tests test_markers.cpp test_files.cpp test_measures.cpp test_geodesics.cpp)
target_link_libraries(landmarks_tests PRIVATE soma_nodes_measure soma_nodes_landmarks soma_hw GTest::gtest_main)
gtest_discover_tests(landmarks_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# validate_tests: `soma validate`'s statistics, the harness on cheap pipelines, bad input (issue 8).
if(TARGET soma_nodes_stats)
  add_executable(validate_tests test_validation.cpp)
  target_link_libraries(validate_tests PRIVATE soma_nodes soma_nodes_measure soma_nodes_landmarks soma_hw GTest::gtest_main)
  target_compile_definitions(validate_tests PRIVATE SOMA_LANDMARK_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(validate_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  # The command line end to end, truth as the scan: all 28 measurements pass, MAE 0.
  add_test(NAME validate_cli_truth_as_scan
    COMMAND soma validate --subjects 3 --quick --resolution 32 --quiet --pipeline ${CMAKE_CURRENT_SOURCE_DIR}/validate_self.yaml
            --out ${CMAKE_CURRENT_BINARY_DIR}/validate_cli --cache ${CMAKE_CURRENT_BINARY_DIR}/validate_cli/cache)
  set_tests_properties(validate_cli_truth_as_scan PROPERTIES TIMEOUT 300
    PASS_REGULAR_EXPRESSION "^28 of 28 measurements pass ISO 20685-1, overall MAE 0.00 mm")
endif()
