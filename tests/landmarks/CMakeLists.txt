# landmarks_tests: marker detection on virtual scans, landmark files, measurement kinds against
# analytic phantoms, measure.standard on the virtual subject's truth.
add_executable(landmarks_tests test_markers.cpp test_files.cpp test_measures.cpp)
target_link_libraries(landmarks_tests PRIVATE soma_anthro soma_hw GTest::gtest_main)
gtest_discover_tests(landmarks_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
