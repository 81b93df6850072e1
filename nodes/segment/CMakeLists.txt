# segment.*: body segmentation from horizontal sections, the JMAPT and CGAL mean-curvature-flow
# skeletons. CGAL stays in mcf_skeleton.cpp, the slowest unit, listed first.
find_package(CGAL REQUIRED)
# CGALConfig adds its module folder only on the first find_package in a build (remesh may come first).
include(${CGAL_DIR}/CGAL_Eigen3_support.cmake)
soma_node_family(segment
  SOURCES mcf_skeleton.cpp body_segmentation.cpp trunk_levels.cpp vertex_labels.cpp sections.cpp frame_table.cpp
          jmapt_skeleton.cpp segment_nodes.cpp
  FAMILIES lines
  LINK soma_geometry soma_io soma_vdb TBB::tbb Eigen3::Eigen
  PRIVATE CGAL::CGAL CGAL::Eigen3_support)
