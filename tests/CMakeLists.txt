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

# soma_test(TARGET SOURCES file... [LINK library...] [BINARY] [LONG ...] [SAMPLE ...] [PROPERTIES ...])
# A GoogleTest program of one test folder: links LINK and GTest, finds the shared data
# (SOMA_SHARED_DATA, SOMA_SHARED_DATA_DIR) and, with BINARY, the soma program (SOMA_BINARY) and
# the shipped pipelines (SOMA_PIPELINES); tests get a 300 s timeout unless PROPERTIES say otherwise.
function(soma_test target)
  cmake_parse_arguments(arg "BINARY" "" "SOURCES;LINK;LONG;SAMPLE;PROPERTIES" ${ARGN})
  add_executable(${target} ${arg_SOURCES})
  target_link_libraries(${target} PRIVATE ${arg_LINK} GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE SOMA_SHARED_DATA="${SOMA_SHARED_DATA}"
                             SOMA_SHARED_DATA_DIR="${SOMA_SHARED_DATA}")
  if(arg_BINARY)
    target_compile_definitions(${target} PRIVATE SOMA_BINARY="$<TARGET_FILE:soma>"
                               SOMA_PIPELINES="${PROJECT_SOURCE_DIR}/pipelines" SOMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${target} soma)
  endif()
  soma_use_pch(${target})
  set(properties TIMEOUT 300)
  if(arg_PROPERTIES)
    set(properties ${arg_PROPERTIES})
  endif()
  soma_discover_tests(${target} LONG ${arg_LONG} SAMPLE ${arg_SAMPLE} PROPERTIES ${properties})
endfunction()

# One folder of tests per folder of the tree: tests/X tests X/, tests/nodes/F the node family nodes/F.
set(SOMA_SKIP_SUITES "" CACHE STRING "test suites to leave out of this build (e.g. work in progress)")
foreach(suite graph io geometry vdb hw nodes apps)
  if(NOT suite IN_LIST SOMA_SKIP_SUITES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
if(SOMA_BENCH)
  add_subdirectory(bench)
endif()

# Every C++ file is laid out as .clang-format says (scripts/format.sh rewrites them): the test
# names the files that differ; skipped without clang-format 14.
add_test(NAME Style.EveryCppFileIsLaidOutByClangFormat COMMAND ${PROJECT_SOURCE_DIR}/scripts/format.sh --check)
set_tests_properties(Style.EveryCppFileIsLaidOutByClangFormat PROPERTIES SKIP_RETURN_CODE 77)

# The benchmark programs that include OpenVDB reuse the library's precompiled header.
foreach(target bench_apt bench_pipeline bench_scan bench_remesh bench_poisson_solve remesh_tool bench_fastmarch
               bench_filter bench_cass_bodies bench_geodesics)
  if(TARGET ${target})
    soma_use_pch(${target})
  endif()
endforeach()
