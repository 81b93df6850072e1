# The engine: knows no geometry.
add_library(soma_graph STATIC
  atomic_file.cpp cache.cpp cli.cpp evaluator.cpp hash.cpp keys.cpp node.cpp params.cpp pipeline.cpp
  run_record.cpp value.cpp)
target_include_directories(soma_graph PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_graph PUBLIC TBB::tbb nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp CLI11::CLI11 xxhash::xxhash)
target_compile_definitions(soma_graph PRIVATE SOMA_VERSION="${PROJECT_VERSION}")
