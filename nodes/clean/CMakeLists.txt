# clean.*: scan cleaning (floor, outliers, fragments, layers, mesh repair). CGAL (the AABB tree of
# the outward-winding votes) stays in orientation.cpp.
find_package(CGAL REQUIRED)
soma_node_family(clean
  SOURCES orientation.cpp scan_cleaning.cpp clean_nodes.cpp
  LINK soma_geometry soma_io soma_vdb TBB::tbb Eigen3::Eigen
  PRIVATE CGAL::CGAL)
