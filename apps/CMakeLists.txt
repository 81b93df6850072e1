add_executable(soma soma/main.cpp)
target_link_libraries(soma PRIVATE soma_nodes soma_graph)
# The binary sits at the top of the build folder: build/release/soma.
set_target_properties(soma PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
