# clean suite (issue 4): scan cleaning, remesh.poisson and remesh.vdb on synthetic scans with
# known truth (phantoms; MakeHuman from ../shared/data when present), and bad input.
find_package(CGAL REQUIRED) # the reference of poisson_reference_test.cpp
include(${CGAL_DIR}/CGAL_Eigen3_support.cmake)
add_executable(clean_tests synthetic_scan.cpp clean_test.cpp orientation_test.cpp fidelity_test.cpp sparse_scan_test.cpp remesh_test.cpp poisson_reference_test.cpp)
target_link_libraries(clean_tests PRIVATE soma_nodes GTest::gtest_main CGAL::CGAL CGAL::Eigen3_support)
if(SOMA_SANITIZE)
  # CGAL's own Poisson function is the reference here: the -fsanitize=null exemption of
  # nodes/remesh/CMakeLists.txt applies (its Cell_hint binds a reference to a null cell).
  set_source_files_properties(poisson_reference_test.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=null)
endif()
target_compile_definitions(clean_tests PRIVATE SOMA_SHARED_DATA_DIR="${SOMA_SHARED_DATA}")
gtest_discover_tests(clean_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
