# Node families, one folder each; every family registers itself in register.cpp. The graph-free
# libraries (soma_clean, soma_stats, soma_anthro; soma_remesh and soma_segment_cgal come from the
# top level, first) hold the algorithms; soma_nodes holds the node declarations and values.
# Within each library the slowest units are listed first (see the top-level CMakeLists.txt).
find_package(CGAL REQUIRED)
include(${CGAL_DIR}/CGAL_Eigen3_support.cmake)

# Landmarks and standard measurements, graph-free. Geodesic surface lengths (the heat method and
# exact shortest paths) compile in geodesic_cgal.cpp only.
add_library(soma_anthro STATIC measure/standard_measures.cpp measure/geodesic_cgal.cpp
  landmarks/marker_detection.cpp landmarks/landmark_sets.cpp measure/geodesic_length.cpp)
target_include_directories(soma_anthro PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_anthro PUBLIC soma_geometry soma_io soma_vdb soma_graph
                      PRIVATE nlohmann_json::nlohmann_json CGAL::CGAL CGAL::Eigen3_support)
soma_use_pch(soma_anthro)
if(SOMA_SANITIZE)
  # CGAL 5.5's Eigen_sparse_matrix() leaves m_is_symmetric unset and the heat method swaps it
  # (a load of an indeterminate bool): not ours to fix, so that one check is off in this file.
  set_source_files_properties(measure/geodesic_cgal.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=bool)
endif()

add_subdirectory(clean)
add_subdirectory(stats)

add_library(soma_nodes STATIC
  lines/centerlines.cpp fastmarch/fastmarch_nodes.cpp values/grid_stack_value.cpp
  measure/validate_command.cpp segment/body_segmentation.cpp segment/trunk_levels.cpp segment/vertex_labels.cpp
  register.cpp
  acquire/phantom_node.cpp acquire/acquire_nodes.cpp
  apt/apt_nodes.cpp
  cass/cass.cpp cass/cass_nodes.cpp
  clean/clean_nodes.cpp
  fastmarch/rsg_label.cpp
  io/io_nodes.cpp
  landmarks/landmarks_nodes.cpp
  lines/lines_nodes.cpp
  measure/trunk_profile.cpp measure/plausibility.cpp measure/body_views.cpp measure/qc_page.cpp measure/measure_nodes.cpp measure/standard_nodes.cpp measure/validation.cpp
  remesh/remesh_nodes.cpp remesh/surface_quality.cpp
  segment/sections.cpp segment/frame_table.cpp segment/segment_nodes.cpp segment/jmapt_skeleton.cpp
  stats/stats_analyses.cpp stats/stats_nodes.cpp stats/stats_command.cpp
  values/values.cpp values/mesh_stats.cpp values/table_value.cpp values/landmarks_value.cpp
  values/graph_value.cpp values/document_value.cpp values/points_value.cpp
  vdb/vdb_nodes.cpp)
target_include_directories(soma_nodes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_nodes PUBLIC soma_graph soma_io soma_vdb soma_hw soma_clean soma_remesh
                      soma_segment_cgal soma_anthro soma_stats spdlog::spdlog CLI11::CLI11
                      Eigen3::Eigen TBB::tbb PNG::PNG)
soma_use_pch(soma_nodes)
# soma validate runs the shipped pipelines.
set_source_files_properties(measure/validate_command.cpp PROPERTIES
  COMPILE_DEFINITIONS SOMA_PIPELINE_DIR="${PROJECT_SOURCE_DIR}/pipelines")
