# geometry_tests: the geometry layer against shapes whose answer is known by construction.
add_executable(geometry_tests test_mesh_topology.cpp test_hull2d.cpp test_half_edge_mesh.cpp)
target_link_libraries(geometry_tests PRIVATE soma_geometry GTest::gtest_main)
gtest_discover_tests(geometry_tests DISCOVERY_TIMEOUT 60)
