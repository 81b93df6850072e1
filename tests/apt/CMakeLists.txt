# apt_tests: the Area Projection Transform against closed forms and a brute-force reference,
# the GridStack value and the apt.* / vdb.export nodes.
add_executable(apt_tests test_apt_values.cpp test_apt_reference.cpp test_apt_multiscale.cpp test_apt_nodes.cpp)
target_link_libraries(apt_tests PRIVATE soma_nodes soma_vdb soma_hw GTest::gtest_main)
gtest_discover_tests(apt_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
