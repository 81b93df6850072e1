# soma_remesh: watertight surfaces from cleaned scans, graph-free. CGAL stays in cgal_tools.cpp
# (Poisson, normals, isotropic remeshing, self-intersection test); OpenVDB in level_set_remesh.cpp.
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)
add_library(soma_remesh STATIC cgal_tools.cpp level_set_remesh.cpp remesh_common.cpp)
target_include_directories(soma_remesh PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_remesh PUBLIC soma_clean soma_vdb soma_io TBB::tbb PRIVATE CGAL::CGAL CGAL::Eigen3_support)
