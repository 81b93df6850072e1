# Node families, one folder each; every family registers itself in register.cpp.
add_library(soma_nodes STATIC
  register.cpp
  values/values.cpp values/mesh_stats.cpp values/table_value.cpp
  io/io_nodes.cpp
  vdb/vdb_nodes.cpp
  acquire/phantom_node.cpp
  acquire/acquire_nodes.cpp values/landmarks_value.cpp
  values/grid_stack_value.cpp
  apt/apt_nodes.cpp)
target_include_directories(soma_nodes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_nodes PUBLIC soma_graph soma_io soma_vdb soma_hw spdlog::spdlog)

if(NOT stats IN_LIST SOMA_SKIP_SUITES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/stats/CMakeLists.txt)
  add_subdirectory(stats)
  # The stats nodes and `soma stats` live in soma_nodes; the statistics library stays graph-free.
  target_sources(soma_nodes PRIVATE stats/stats_analyses.cpp stats/stats_nodes.cpp stats/stats_command.cpp)
  target_link_libraries(soma_nodes PUBLIC soma_stats CLI11::CLI11)
  target_compile_definitions(soma_nodes PRIVATE SOMA_HAVE_STATS)
endif()

# Clean and remesh families (issue 4): graph-free libraries plus their node declarations.
add_subdirectory(clean)
add_subdirectory(remesh)
target_sources(soma_nodes PRIVATE clean/clean_nodes.cpp remesh/remesh_nodes.cpp remesh/surface_quality.cpp)
target_link_libraries(soma_nodes PUBLIC soma_clean soma_remesh)

# Segment and measure families (issue 7); CGAL (the curve skeleton) stays in nodes/segment's own library.
add_subdirectory(segment)
target_sources(soma_nodes PRIVATE values/graph_value.cpp values/document_value.cpp
  segment/sections.cpp segment/body_segmentation.cpp segment/frame_table.cpp
  segment/segment_nodes.cpp measure/trunk_profile.cpp measure/measure_nodes.cpp)
target_link_libraries(soma_nodes PUBLIC soma_segment_cgal Eigen3::Eigen TBB::tbb)

# Landmarks and standard measurements (issue 8): graph-free algorithms in soma_anthro, nodes in soma_nodes.
add_library(soma_anthro STATIC landmarks/marker_detection.cpp landmarks/landmark_sets.cpp measure/standard_measures.cpp)
target_include_directories(soma_anthro PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_anthro PUBLIC soma_io soma_vdb soma_graph PRIVATE nlohmann_json::nlohmann_json)
target_sources(soma_nodes PRIVATE landmarks/landmarks_nodes.cpp measure/standard_nodes.cpp)
# Geodesic surface lengths (issue 8): the heat method and exact shortest paths compile in geodesic_cgal.cpp only.
find_package(CGAL REQUIRED)
include(${CGAL_DIR}/CGAL_Eigen3_support.cmake)
target_sources(soma_anthro PRIVATE measure/geodesic_length.cpp measure/geodesic_cgal.cpp)
target_link_libraries(soma_anthro PRIVATE CGAL::CGAL CGAL::Eigen3_support)
if(SOMA_SANITIZE)
  # CGAL 5.5's Eigen_sparse_matrix() leaves m_is_symmetric unset and the heat method swaps it
  # (a load of an indeterminate bool): not ours to fix, so that one check is off in this file.
  set_source_files_properties(measure/geodesic_cgal.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=bool)
endif()
target_link_libraries(soma_nodes PUBLIC soma_anthro)

# Salient points, fast marching and radial symmetry graphs (issue 6).
target_sources(soma_nodes PRIVATE values/points_value.cpp cass/cass.cpp cass/cass_nodes.cpp fastmarch/fastmarch_nodes.cpp
  lines/lines_nodes.cpp)
target_sources(soma_nodes PRIVATE fastmarch/rsg_label.cpp lines/centerlines.cpp segment/jmapt_skeleton.cpp)

# soma validate (issue 8): the cohort harness needs the statistics library.
if(TARGET soma_stats)
  target_sources(soma_nodes PRIVATE measure/validation.cpp measure/validate_command.cpp)
  set_source_files_properties(measure/validate_command.cpp PROPERTIES COMPILE_DEFINITIONS SOMA_PIPELINE_DIR="${PROJECT_SOURCE_DIR}/pipelines")
endif()
