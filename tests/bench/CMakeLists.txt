# Google Benchmark programs; build in Release (-O2) before quoting their figures.
add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE soma_nodes benchmark::benchmark)
