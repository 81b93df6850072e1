# apt.* nodes end to end, and the Blender round trip (docs/blender.md): soma writes a MAPT stack of
# the built-in body, headless Blender lists its grids and renders the JMAPT over the body. The
# round trip fails, saying so, without blender.
soma_test(nodes_apt_tests SOURCES test_apt_nodes.cpp LINK soma_nodes)
add_test(NAME apt_blender_round_trip
         COMMAND ${CMAKE_COMMAND} -DSOMA=$<TARGET_FILE:soma>
                 -DSCRIPT=${PROJECT_SOURCE_DIR}/tools/blender/soma_blender.py
                 -DPIPELINE=${CMAKE_CURRENT_SOURCE_DIR}/blender/body_stack.yaml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/blender_round_trip
                 -DEXPECTED_GRIDS=mapt_r0.040,mapt_r0.070,mapt_r0.100,mapt_r0.130,jmapt,smapt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/blender/blender_round_trip.cmake)
set_tests_properties(apt_blender_round_trip PROPERTIES LABELS blender TIMEOUT 300)
