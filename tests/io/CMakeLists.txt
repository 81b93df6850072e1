# io_tests: readers, writers, units and the real body meshes in ../shared/data (skipped if absent).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(io_tests
    test_csv_records.cpp
    test_errors.cpp
    test_obj.cpp
    test_off_stl_xyz.cpp
    test_ply.cpp
    test_shared_data.cpp
    test_units.cpp
    test_body_frame.cpp)
target_link_libraries(io_tests PRIVATE soma_io GTest::gtest_main)

# The shared data sit beside the repository (../shared/data), never inside it.
get_filename_component(_soma_repo_root "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(SOMA_SHARED_DATA_DIR "${_soma_repo_root}/../shared/data" CACHE PATH "Shared test data (MakeHuman, SMPL)")
get_filename_component(_soma_shared_data "${SOMA_SHARED_DATA_DIR}" ABSOLUTE)
target_compile_definitions(io_tests PRIVATE SOMA_SHARED_DATA="${_soma_shared_data}")

gtest_discover_tests(io_tests DISCOVERY_TIMEOUT 30)
