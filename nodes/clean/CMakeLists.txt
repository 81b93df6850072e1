# soma_clean: scan cleaning (floor, outliers, fragments, layers, mesh repair) and point /
# surface distance queries; graph-free. Neighbour queries use nanoflann (Debian libnanoflann-dev,
# header only). CGAL (the AABB tree of the outward-winding votes) stays in orientation.cpp.
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
find_package(CGAL REQUIRED)
add_library(soma_clean STATIC orientation.cpp scan_cleaning.cpp mesh_geometry.cpp surface_distance.cpp)
target_include_directories(soma_clean PUBLIC ${PROJECT_SOURCE_DIR} ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(soma_clean PUBLIC soma_io soma_vdb TBB::tbb Eigen3::Eigen PRIVATE CGAL::CGAL)
soma_use_pch(soma_clean)
