# soma_geometry: the one geometry layer every family looks in before writing geometry: mesh
# measures and repairs (normals, areas, components, compaction), edge and boundary-loop topology,
# point and surface distance queries, closest points on triangles, 2D convex hulls, principal axes
# of point sets. Below vdb/, hw/ and nodes/, above io/; graph-free. Neighbour queries use nanoflann
# (Debian libnanoflann-dev, header only); closest points use OpenVDB's math (libopenvdb).
# Half-edge topology (ordered boundary loops, one-rings) and decimation use OpenMesh
# (libopenmesh-dev), in half_edge_mesh.cpp only.
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
find_package(OpenMesh REQUIRED)
add_library(soma_geometry STATIC mesh_geometry.cpp surface_distance.cpp half_edge_mesh.cpp)
target_include_directories(soma_geometry PUBLIC ${PROJECT_SOURCE_DIR} ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(soma_geometry PUBLIC soma_io OpenVDB::openvdb TBB::tbb Eigen3::Eigen PRIVATE OpenMeshCore OpenMeshTools)
