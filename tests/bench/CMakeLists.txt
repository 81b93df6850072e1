# Google Benchmark programs; build in Release (-O2) before quoting their figures. Each reports
# ratios against a baseline measured in the same process.
add_executable(bench_apt bench_apt.cpp)
target_link_libraries(bench_apt PRIVATE soma_vdb soma_hw soma_nodes_clean benchmark::benchmark)

add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE soma_nodes benchmark::benchmark)

add_executable(bench_scan bench_scan.cpp)
target_link_libraries(bench_scan PRIVATE soma_hw benchmark::benchmark)

# Clean and remesh: bench_remesh (Google Benchmark, ratios to a VDB round trip),
# bench_poisson_solve (the parallel solve against Eigen's serial CG on one system) and
# remesh_tool, the C++ side of the peer comparison tests/bench/remesh_peers.sh (not in ctest).
add_executable(bench_remesh bench_remesh.cpp ../nodes/clean/synthetic_scan.cpp)
target_link_libraries(bench_remesh PRIVATE soma_nodes benchmark::benchmark)
target_compile_definitions(bench_remesh PRIVATE SOMA_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
add_executable(bench_poisson_solve bench_poisson_solve.cpp)
target_link_libraries(bench_poisson_solve PRIVATE soma_nodes benchmark::benchmark)
add_executable(remesh_tool remesh_tool.cpp ../nodes/clean/synthetic_scan.cpp)
target_link_libraries(remesh_tool PRIVATE soma_nodes)
target_compile_definitions(remesh_tool PRIVATE SOMA_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# Fast marching: voxels/s against tools::FastSweeping sdfToSdf on the same active set.
add_executable(bench_fastmarch bench_fastmarch.cpp)
target_link_libraries(bench_fastmarch PRIVATE soma_vdb benchmark::benchmark_main)
# Grid smoothing (cass.extract's first step): our box passes against tools::Filter on a body's MAPT.
add_executable(bench_filter bench_filter.cpp)
target_link_libraries(bench_filter PRIVATE soma_vdb soma_hw benchmark::benchmark)
# CASS repeatability, rsg.label transfer and arm centerlines on the built-in body: a
# plain program printing the tables of docs/cass.md (minutes; not in ctest).
add_executable(bench_cass_bodies bench_cass_bodies.cpp)
target_link_libraries(bench_cass_bodies PRIVATE soma_nodes)
# Geodesic surface lengths: method errors on a sphere, heat vs exact vs the hole-jumping
# distance map on the built-in body and its raw scan; prints docs/anthropometry.md's figures.
add_executable(bench_geodesics bench_geodesics.cpp)
target_link_libraries(bench_geodesics PRIVATE soma_nodes_measure soma_nodes_landmarks soma_hw)
# The whole file route on 55k- and 1M-vertex exports, cold (the file route's speed goals), against
# reading the file and, where installed, MeshLab's screened Poisson.
add_executable(bench_file_route bench_file_route.cpp)
target_link_libraries(bench_file_route PRIVATE soma_nodes benchmark::benchmark)
target_compile_definitions(bench_file_route PRIVATE SOMA_PIPELINES="${PROJECT_SOURCE_DIR}/pipelines")
# Topology queries and decimation on a 400k-vertex scan: our arrays, OpenMesh and
# CGAL's edge collapse on the same input; docs/geometry_libraries.md quotes it.
add_executable(bench_mesh_topology bench_mesh_topology.cpp)
target_link_libraries(bench_mesh_topology PRIVATE soma_hw soma_geometry CGAL::CGAL benchmark::benchmark)
# Hole sizes of cleaned body scans (virtual scanner; SCAPE exports): remesh.vdb's default hole size.
add_executable(hole_sizes hole_sizes.cpp)
target_link_libraries(hole_sizes PRIVATE soma_nodes soma_geometry) # surface_quality is in soma_nodes
