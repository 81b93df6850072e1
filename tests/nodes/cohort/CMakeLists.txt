# soma cohort: the manifest, the merged table, and the command on virtual scan files (locally and
# through Snakemake when it is installed), which runs the file route on two subjects.
soma_test(nodes_cohort_tests BINARY
  SOURCES test_manifest.cpp test_cohort_table.cpp test_cohort_command.cpp
  LINK soma_nodes_cohort soma_graph nlohmann_json::nlohmann_json
  PROPERTIES TIMEOUT 1200)
# The Slurm route on a one-node Slurm started by the script itself (root, slurm-wlm and munge
# needed; skipped otherwise).
add_test(NAME CohortSlurm.TheSlurmRouteGivesTheLocalEnginesTable
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/cohort_slurm_check.sh --soma $<TARGET_FILE:soma>
                 --work ${CMAKE_CURRENT_BINARY_DIR}/slurm-check)
set_tests_properties(CohortSlurm.TheSlurmRouteGivesTheLocalEnginesTable PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
                     RUN_SERIAL TRUE)
