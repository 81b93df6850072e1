# soma_node_family(FAMILY SOURCES file... [FAMILIES family...] [LINK target...] [PRIVATE target...])
# One node family = one folder nodes/FAMILY/ = one library soma_nodes_FAMILY, holding the family's
# algorithms and its node declarations. FAMILIES names the other families it uses (soma_nodes_values
# always), LINK the libraries of the lower layers it uses in its headers, PRIVATE the rest. Each
# family's link check (tests/nodes/CMakeLists.txt) links nothing else, so a use of a family not
# named here fails at link time.
function(soma_node_family family)
  cmake_parse_arguments(arg "" "" "SOURCES;FAMILIES;LINK;PRIVATE" ${ARGN})
  set(target soma_nodes_${family})
  add_library(${target} STATIC ${arg_SOURCES})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  list(TRANSFORM arg_FAMILIES PREPEND soma_nodes_)
  if(NOT family STREQUAL "values")
    list(PREPEND arg_FAMILIES soma_nodes_values)
  endif()
  target_link_libraries(${target} PUBLIC ${arg_FAMILIES} ${arg_LINK} PRIVATE ${arg_PRIVATE})
  soma_use_pch(${target})
  set_property(GLOBAL APPEND PROPERTY SOMA_NODE_FAMILIES ${family})
endfunction()
