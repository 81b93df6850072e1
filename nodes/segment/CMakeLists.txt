# The CGAL mean-curvature-flow skeleton, alone in its library: CGAL is slow to compile.
find_package(CGAL REQUIRED)
# CGALConfig adds its module folder only on the first find_package in a build (remesh may come first).
include(${CGAL_DIR}/CGAL_Eigen3_support.cmake)
add_library(soma_segment_cgal STATIC mcf_skeleton.cpp)
target_include_directories(soma_segment_cgal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_segment_cgal PUBLIC soma_io soma_graph PRIVATE CGAL::CGAL CGAL::Eigen3_support)
soma_use_pch(soma_segment_cgal)
