# Published values (Shrout & Fleiss 1979) and agreement with SciPy and R/psych, which the tests
# run themselves on the same data (they skip, saying why, when absent); the Table value, the
# stats nodes through the engine and `soma stats` as a child process. The reference tools start
# a Python or R process per test: discovery gets room.
soma_test(nodes_stats_tests BINARY
  SOURCES support.cpp test_distributions.cpp test_shrout_fleiss.cpp test_against_scipy.cpp test_against_r.cpp
          test_errors.cpp test_table.cpp test_report.cpp test_table_value.cpp test_stats_nodes.cpp test_stats_command.cpp
  LINK soma_nodes)
target_compile_definitions(nodes_stats_tests PRIVATE SOMA_STATS_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
