# soma_clean: scan cleaning (floor, outliers, fragments, layers, mesh repair); graph-free. Its
# geometry comes from soma_geometry. CGAL (the AABB tree of the outward-winding votes) stays in
# orientation.cpp.
find_package(CGAL REQUIRED)
add_library(soma_clean STATIC orientation.cpp scan_cleaning.cpp)
target_include_directories(soma_clean PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_clean PUBLIC soma_geometry soma_io soma_vdb TBB::tbb Eigen3::Eigen PRIVATE CGAL::CGAL)
soma_use_pch(soma_clean)
