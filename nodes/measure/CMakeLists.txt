# measure.* and `soma validate`: trunk profiles, Table 1's standard measurements, plausibility,
# QC pages, the validation harness. Geodesic surface lengths (the heat method and exact shortest
# paths) compile in geodesic_cgal.cpp only, the slowest unit, listed first.
find_package(CGAL REQUIRED)
include(${CGAL_DIR}/CGAL_Eigen3_support.cmake)
soma_node_family(measure
  SOURCES geodesic_cgal.cpp standard_measures.cpp geodesic_length.cpp trunk_profile.cpp plausibility.cpp
          body_views.cpp qc_page.cpp measure_nodes.cpp standard_nodes.cpp validation.cpp validate_command.cpp
  FAMILIES segment stats
  LINK soma_geometry soma_io soma_vdb soma_hw
  PRIVATE nlohmann_json::nlohmann_json CGAL::CGAL CGAL::Eigen3_support CLI11::CLI11 PNG::PNG)
if(SOMA_SANITIZE)
  # CGAL 5.5's Eigen_sparse_matrix() leaves m_is_symmetric unset and the heat method swaps it
  # (a load of an indeterminate bool): not ours to fix, so that one check is off in this file.
  set_source_files_properties(geodesic_cgal.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=bool)
endif()
