# Precompiled headers for the units that include OpenVDB (docs/building.md has the figures).
# Parsing <openvdb/openvdb.h>, TBB, Eigen and fmt took 3-4 s of a typical node unit's 5 s; one
# precompiled header, built once in soma_pch and reused by every target that links it, parses
# them once per build. SOMA_PCH=OFF builds without it (to check that every unit includes what
# it uses).
option(SOMA_PCH "Precompile the OpenVDB, TBB, Eigen and fmt headers" ON)

add_library(soma_pch OBJECT ${CMAKE_CURRENT_LIST_DIR}/soma_pch.cpp)
# Consumers get these usage requirements too, so their definitions (FMT_SHARED, SPDLOG_*) match
# the header's: GCC refuses a precompiled header built with other macros.
target_link_libraries(soma_pch PUBLIC OpenVDB::openvdb TBB::tbb Eigen3::Eigen spdlog::spdlog)
if(SOMA_PCH)
  target_precompile_headers(soma_pch PRIVATE
    <openvdb/openvdb.h> <tbb/blocked_range.h> <tbb/parallel_for.h> <tbb/parallel_reduce.h>
    <Eigen/Core> <fmt/format.h>
    <algorithm> <array> <cmath> <functional> <map> <memory> <string> <unordered_map> <vector>)
  # A header that cannot be used (flags differ) is reported instead of silently parsed again.
  target_compile_options(soma_pch PUBLIC -Winvalid-pch)
  # A header without a timestamp has the same bytes every build, so ccache can match it.
  target_compile_options(soma_pch PRIVATE $<$<CXX_COMPILER_ID:Clang>:SHELL:-Xclang -fno-pch-timestamp>)
endif()

# soma_use_pch(TARGET): TARGET reuses soma_pch's precompiled header. Only for targets whose
# flags match soma_pch's (every target of this tree; CGAL's -frounding-math is checked by GCC).
function(soma_use_pch target)
  target_link_libraries(${target} PRIVATE soma_pch)
  if(SOMA_PCH)
    target_precompile_headers(${target} REUSE_FROM soma_pch)
  endif()
endfunction()
