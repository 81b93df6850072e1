# apt_tests: the Area Projection Transform against closed forms and a brute-force reference,
# the GridStack value and the apt.* / vdb.export nodes, the medial-axis relation (thesis
# Figure 12) and robustness to holes (Figure 21; shared data: the armadillo, a MakeHuman body).
add_executable(apt_tests test_apt_values.cpp test_apt_reference.cpp test_apt_multiscale.cpp test_apt_nodes.cpp
                         test_apt_medial_axis.cpp test_apt_holes.cpp
                         test_apt_pruning.cpp # test_apt_pruning: output sparsity (issue 5, performance)
                         test_apt_fourier.cpp) # the sphere kernel by FFT equals the direct sum
target_link_libraries(apt_tests PRIVATE soma_nodes soma_vdb soma_hw GTest::gtest_main)
target_compile_definitions(apt_tests PRIVATE SOMA_SHARED_DATA="${SOMA_SHARED_DATA}")
gtest_discover_tests(apt_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The Blender round trip (docs/blender.md): soma writes a MAPT stack of the built-in body, headless
# Blender lists its grids and renders the JMAPT over the body. Fails, saying so, without blender.
add_test(NAME apt_blender_round_trip
         COMMAND ${CMAKE_COMMAND} -DSOMA=$<TARGET_FILE:soma>
                 -DSCRIPT=${PROJECT_SOURCE_DIR}/tools/blender/soma_blender.py
                 -DPIPELINE=${CMAKE_CURRENT_SOURCE_DIR}/blender/body_stack.yaml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/blender_round_trip
                 -DEXPECTED_GRIDS=mapt_r0.040,mapt_r0.070,mapt_r0.100,mapt_r0.130,jmapt,smapt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/blender/blender_round_trip.cmake)
set_tests_properties(apt_blender_round_trip PROPERTIES LABELS blender TIMEOUT 300)
