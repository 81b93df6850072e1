# The sparse-volume toolkit: usable without the graph. Heavy OpenVDB tools stay in these few
# translation units.
add_library(soma_vdb STATIC area_projection.cpp filter.cpp grid_io.cpp mesh_volume.cpp)
target_include_directories(soma_vdb PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_vdb PUBLIC OpenVDB::openvdb TBB::tbb)
