include(GoogleTest)
set(SOMA_SHARED_DATA ${PROJECT_SOURCE_DIR}/../shared/data)

set(SOMA_SKIP_SUITES "" CACHE STRING "test suites to leave out of this build (e.g. work in progress)")
foreach(suite graph nodes io stats apt hw clean segment landmarks cass)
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
