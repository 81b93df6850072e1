# The engine: knows no geometry.
add_library(soma_graph STATIC
  atomic_file.cpp build_info.cpp cache.cpp cli.cpp cli_help.cpp evaluator.cpp hash.cpp keys.cpp node.cpp params.cpp pipeline.cpp
  run_record.cpp value.cpp)
target_include_directories(soma_graph PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_graph PUBLIC TBB::tbb nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp CLI11::CLI11 xxhash::xxhash)

# `soma --version`: the commit is read at every build, the rest when configured.
add_custom_target(soma_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_commit.h
          -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_commit.h
  COMMENT "" VERBATIM)
add_dependencies(soma_graph soma_build_commit)
# shippedPipeline: the installed pipelines, where no working folder holds its own.
set_source_files_properties(pipeline.cpp PROPERTIES COMPILE_DEFINITIONS SOMA_PIPELINE_DIR="${PROJECT_SOURCE_DIR}/pipelines")
target_include_directories(soma_graph PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
set(soma_build "${CMAKE_BUILD_TYPE}")
if(SOMA_SANITIZE)
  string(APPEND soma_build " + AddressSanitizer/UBSan")
endif()
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "SOMA_VERSION=\"${PROJECT_VERSION}\";SOMA_BUILD=\"${soma_build}\";SOMA_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";SOMA_YAML_CPP=\"${yaml-cpp_VERSION}\"")
