# One folder of tests per node family (nodes/F is tested in tests/nodes/F).
foreach(family acquire apt cass clean cohort fit io landmarks lines measure remesh retrieve rsg segment serve stats vdb)
  add_subdirectory(${family})
endforeach()

# Each node family links only what its CMakeLists.txt names (cmake/SomaNodeFamily.cmake): one
# program per family calls the family's registration, which pulls in every node it declares, and
# links that family's library alone, so a use of an undeclared family or library fails to link.
set(_family_registrations
  "acquire|acquire.|soma::nodes::registerAcquireNodes(r), soma::nodes::registerAcquireScanNodes(r)"
  "apt|apt.|soma::nodes::registerAptNodes(r)"
  "cass|cass.|soma::nodes::registerCassNodes(r)"
  "clean|clean.|soma::nodes::registerCleanNodes(r)"
  "cohort|cohort.|soma::nodes::registerCohortCommand(r)"
  "fastmarch|fastmarch.|soma::nodes::registerFastMarchingNodes(r)"
  "fit|fit.|soma::nodes::registerFitNodes(r)"
  "io|io.|soma::nodes::registerIoNodes(r)"
  "landmarks|landmarks.|soma::nodes::registerLandmarkNodes(r)"
  "lines|lines.|soma::nodes::registerLinesNodes(r)"
  "measure|measure.|soma::nodes::registerMeasureNodes(r), soma::nodes::registerStandardMeasureNodes(r), soma::nodes::registerValidateCommand(r)"
  "remesh|remesh.|soma::nodes::registerRemeshNodes(r)"
  "retrieve|retrieve.|soma::nodes::registerRetrieveCommand(r)"
  "rsg|rsg.|soma::nodes::registerRsgNodes(r)"
  "serve|serve.|soma::nodes::registerServeCommand(r)"
  "segment|segment.|soma::nodes::registerSegmentNodes(r)"
  "stats|stats.|soma::nodes::registerStatsNodes(r)"
  "vdb|vdb.|soma::nodes::registerVdbNodes(r)")
foreach(entry ${_family_registrations})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 family)
  list(GET parts 1 prefix)
  list(GET parts 2 calls)
  # CMake passes no function-like macro on the command line: a generated unit defines both.
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/link_check_${family}.cpp CONTENT
       "#define SOMA_FAMILY_PREFIX \"${prefix}\"\n#define SOMA_FAMILY_REGISTER(r) (${calls})\n#include \"${CMAKE_CURRENT_SOURCE_DIR}/family_link_check.cpp\"\n")
  add_executable(link_check_${family} ${CMAKE_CURRENT_BINARY_DIR}/link_check_${family}.cpp)
  target_link_libraries(link_check_${family} PRIVATE soma_nodes_${family})
  add_test(NAME NodeFamily.${family}LinksWithItsDeclaredDependenciesAlone COMMAND link_check_${family})
endforeach()
