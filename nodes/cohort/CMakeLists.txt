# `soma cohort`: a manifest of scan files through a pipeline, one `soma run` process a subject
# (locally, or as a Snakefile), then the cohort table and its report (which uses nodes/stats).
soma_node_family(cohort
  SOURCES manifest.cpp cohort_run.cpp cohort_table.cpp cohort_report.cpp cohort_command.cpp
  FAMILIES stats
  LINK soma_graph
  PRIVATE nlohmann_json::nlohmann_json CLI11::CLI11)
