# cass_tests (issue 6): fast marching and minimal paths against closed forms, CASS on analytic
# shapes, the Points value and the cass.* / fastmarch.* / rsg.* nodes.
add_executable(cass_tests test_fast_marching.cpp test_cass.cpp test_cass_nodes.cpp test_vesselness.cpp
  test_rsg_label.cpp test_centerlines.cpp)
target_link_libraries(cass_tests PRIVATE soma_nodes soma_vdb soma_hw GTest::gtest_main)
gtest_discover_tests(cass_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
