# Google Benchmark programs; build in Release (-O2) before quoting their figures. Each reports
# ratios against a baseline measured in the same process.
add_executable(bench_apt bench_apt.cpp)
target_link_libraries(bench_apt PRIVATE soma_vdb soma_hw benchmark::benchmark_main)

add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE soma_nodes benchmark::benchmark)

add_executable(bench_scan bench_scan.cpp)
target_link_libraries(bench_scan PRIVATE soma_hw benchmark::benchmark)
