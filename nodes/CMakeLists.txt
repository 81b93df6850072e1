# Node families, one folder and one library each (cmake/SomaNodeFamily.cmake): remesh, segment
# and measure come from the top level, first, for their slow CGAL units. soma_nodes registers
# every family (register.cpp) for the soma binary.
find_package(CGAL REQUIRED) # register.cpp reports CGAL's version
foreach(family values acquire apt cass clean cohort fastmarch fit io landmarks lines retrieve rsg serve stats vdb)
  add_subdirectory(${family})
endforeach()

add_library(soma_nodes STATIC register.cpp)
target_include_directories(soma_nodes PUBLIC ${PROJECT_SOURCE_DIR})
get_property(families GLOBAL PROPERTY SOMA_NODE_FAMILIES)
list(TRANSFORM families PREPEND soma_nodes_)
target_link_libraries(soma_nodes PUBLIC soma_graph ${families} spdlog::spdlog PRIVATE CGAL::CGAL Eigen3::Eigen)
soma_use_pch(soma_nodes)
