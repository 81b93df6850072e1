# remesh.poisson and remesh.vdb on synthetic scans with known truth, their fidelity checks, and
# the Poisson solve against CGAL's own Poisson function.
find_package(CGAL REQUIRED) # the reference of test_poisson_reference.cpp
include(${CGAL_DIR}/CGAL_Eigen3_support.cmake)
soma_test(nodes_remesh_tests BINARY
  SOURCES ../clean/synthetic_scan.cpp test_fidelity.cpp test_remesh.cpp test_poisson_reference.cpp
  LINK soma_nodes CGAL::CGAL CGAL::Eigen3_support)
if(SOMA_SANITIZE)
  # CGAL's own Poisson function is the reference here: the -fsanitize=null exemption of
  # nodes/remesh/CMakeLists.txt applies (its Cell_hint binds a reference to a null cell).
  set_source_files_properties(test_poisson_reference.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=null)
endif()
