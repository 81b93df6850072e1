# soma cohort: the manifest, the merged table, and the command on virtual scan files (locally and
# through Snakemake when it is installed), which runs the file route on two subjects.
soma_test(nodes_cohort_tests BINARY
  SOURCES test_manifest.cpp test_cohort_table.cpp test_cohort_command.cpp
  LINK soma_nodes_cohort soma_graph nlohmann_json::nlohmann_json
  PROPERTIES TIMEOUT 1200)
