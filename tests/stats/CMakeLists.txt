# stats_tests: published values (Shrout & Fleiss 1979) and agreement with SciPy and R/psych,
# which the tests run themselves on the same data (they skip, saying why, when absent).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(stats_tests
  support.cpp
  test_distributions.cpp
  test_shrout_fleiss.cpp
  test_against_scipy.cpp
  test_against_r.cpp
  test_errors.cpp
  test_table.cpp
  test_report.cpp
)
target_link_libraries(stats_tests PRIVATE soma_nodes_stats GTest::gtest_main)
target_compile_definitions(stats_tests PRIVATE
  SOMA_SHARED_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/data"
  SOMA_STATS_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# The reference tools start a Python or R process per test; give discovery room.
gtest_discover_tests(stats_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# stats_node_tests: the Table value, the stats nodes through the engine, and `soma stats` as a
# child process (the binary located at build time).
if(TARGET soma_nodes AND TARGET soma)
  add_executable(stats_node_tests
    support.cpp
    test_table_value.cpp
    test_stats_nodes.cpp
    test_stats_command.cpp
  )
  target_link_libraries(stats_node_tests PRIVATE soma_nodes GTest::gtest_main)
  target_compile_definitions(stats_node_tests PRIVATE
    SOMA_SHARED_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/data"
    SOMA_STATS_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    SOMA_BINARY="$<TARGET_FILE:soma>")
  add_dependencies(stats_node_tests soma)
  gtest_discover_tests(stats_node_tests DISCOVERY_TIMEOUT 60)
endif()
