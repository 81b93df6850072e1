# libFuzzer targets, one per reader, built only with clang and SOMA_FUZZ=ON.
# Usable from the top level (add_subdirectory(tests/fuzz)) or on its own, as scripts/fuzz.sh does:
#   CXX=clang++ cmake -S tests/fuzz -B build-fuzz -DSOMA_FUZZ=ON
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(soma_fuzz CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../io io EXCLUDE_FROM_ALL)
  enable_testing()
endif()

option(SOMA_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
set(SOMA_FUZZ_CI_SECONDS 10 CACHE STRING "Seconds per fuzzer in the short ctest run (label fuzz)")
if(NOT SOMA_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "SOMA_FUZZ needs clang (CXX=clang++); fuzz targets are not built")
  return()
endif()

find_package(spdlog REQUIRED)

# An instrumented copy of soma_io: coverage feedback must reach into the parsers.
get_target_property(_io_sources soma_io SOURCES)
get_target_property(_io_dir soma_io SOURCE_DIR)
list(TRANSFORM _io_sources PREPEND "${_io_dir}/")
set(_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
add_library(soma_io_fuzz STATIC ${_io_sources})
target_include_directories(soma_io_fuzz PUBLIC ${_io_dir}/..)
target_link_libraries(soma_io_fuzz PUBLIC spdlog::spdlog)
target_compile_features(soma_io_fuzz PUBLIC cxx_std_17)
target_compile_options(soma_io_fuzz PRIVATE -fsanitize=fuzzer-no-link ${_sanitizers} -g)

add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE soma_io)

set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME fuzz_seeds COMMAND fuzz_make_seeds ${_work})
set_tests_properties(fuzz_seeds PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_corpus)

foreach(format ply obj off stl xyz)
  add_executable(fuzz_${format} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE SOMA_FUZZ_EXTENSION="${format}")
  target_compile_options(fuzz_${format} PRIVATE -fsanitize=fuzzer ${_sanitizers} -g)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer ${_sanitizers})
  target_link_libraries(fuzz_${format} PRIVATE soma_io_fuzz)
  # The short CI run; scripts/fuzz.sh does long runs.
  add_test(NAME fuzz_${format}_short
           COMMAND fuzz_${format} -max_total_time=${SOMA_FUZZ_CI_SECONDS} -timeout=10 -rss_limit_mb=2048
                   -malloc_limit_mb=256 -max_len=8192 -dict=${_work}/${format}.dict
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/fuzz_${format}-
                   ${_work}/corpus/${format} ${_work}/seeds/${format})
  set_tests_properties(fuzz_${format}_short PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_corpus
                       TIMEOUT 120)
endforeach()
