include(GoogleTest)
set(SOMA_SHARED_DATA ${PROJECT_SOURCE_DIR}/../shared/data)

# The long suite: tests that take over 30 s under ASan (docs/building.md has the times). CI
# (scripts/run-tests.sh) runs every other test and the fixed sample; scripts/run-long-tests.sh
# runs the long suite.
#   soma_discover_tests(TARGET [LONG Suite.Test...] [SAMPLE Suite.Test...] [PROPERTIES ...])
# LONG tests get the label `long`, SAMPLE tests `long_sample`, both stay out of the short suite.
function(soma_discover_tests target)
  cmake_parse_arguments(arg "" "" "LONG;SAMPLE;PROPERTIES" ${ARGN})
  set(all ${arg_LONG} ${arg_SAMPLE})
  list(JOIN all ":" all)
  set(short_filter "*")
  if(all)
    set(short_filter "-${all}")
  endif()
  gtest_discover_tests(${target} TEST_FILTER "${short_filter}" DISCOVERY_TIMEOUT 60 PROPERTIES ${arg_PROPERTIES})
  foreach(kind LONG SAMPLE)
    if(arg_${kind})
      list(JOIN arg_${kind} ":" filter)
      set(label long)
      if(kind STREQUAL SAMPLE)
        set(label long_sample)
      endif()
      gtest_discover_tests(${target} TEST_FILTER "${filter}" DISCOVERY_TIMEOUT 60
                           PROPERTIES ${arg_PROPERTIES} LABELS ${label})
    endif()
  endforeach()
endfunction()

set(SOMA_SKIP_SUITES "" CACHE STRING "test suites to leave out of this build (e.g. work in progress)")
foreach(suite graph nodes io geometry stats apt hw clean segment landmarks cass)
  if(NOT suite IN_LIST SOMA_SKIP_SUITES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
if(SOMA_BENCH)
  add_subdirectory(bench)
endif()

# The suites and programs that include OpenVDB reuse the library's precompiled header.
foreach(target apt_tests cass_tests clean_tests hw_tests hw_nodes_tests landmarks_tests validate_tests
               nodes_tests segment_tests stats_node_tests bench_apt bench_pipeline bench_scan bench_remesh
               bench_poisson_solve remesh_tool bench_fastmarch bench_filter bench_cass_bodies bench_geodesics)
  if(TARGET ${target})
    soma_use_pch(${target})
  endif()
endforeach()
