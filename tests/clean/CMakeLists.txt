# clean suite (issue 4): scan cleaning, remesh.poisson and remesh.vdb on synthetic scans with
# known truth (phantoms; MakeHuman from ../shared/data when present), and bad input.
add_executable(clean_tests synthetic_scan.cpp clean_test.cpp remesh_test.cpp)
target_link_libraries(clean_tests PRIVATE soma_nodes GTest::gtest_main)
target_compile_definitions(clean_tests PRIVATE SOMA_SHARED_DATA_DIR="${SOMA_SHARED_DATA}")
gtest_discover_tests(clean_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
