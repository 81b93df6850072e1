# Measurement kinds against analytic phantoms, geodesic lengths against closed forms, trunk
# descriptors, plausibility against ANSUR II, QC pages, and `soma validate`'s statistics and
# harness on cheap pipelines, with bad input.
soma_test(nodes_measure_tests BINARY
  SOURCES test_measures.cpp test_geodesics.cpp test_trunk_descriptors.cpp test_plausibility.cpp test_qc_page.cpp
          test_validation.cpp
  LINK soma_nodes nlohmann_json::nlohmann_json PNG::PNG)
target_compile_definitions(nodes_measure_tests PRIVATE SOMA_LANDMARK_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# The command line end to end, truth as the scan: all 28 measurements pass, MAE 0.
add_test(NAME validate_cli_truth_as_scan
  COMMAND soma validate --subjects 3 --quick --resolution 32 --quiet --pipeline ${CMAKE_CURRENT_SOURCE_DIR}/validate_self.yaml
          --out ${CMAKE_CURRENT_BINARY_DIR}/validate_cli --cache ${CMAKE_CURRENT_BINARY_DIR}/validate_cli/cache)
set_tests_properties(validate_cli_truth_as_scan PROPERTIES TIMEOUT 300
  PASS_REGULAR_EXPRESSION "^28 of 28 measurements pass ISO 20685-1, overall MAE 0.00 mm")
