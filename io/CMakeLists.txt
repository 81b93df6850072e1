# soma_io: strict mesh and point-cloud readers and writers (PLY, OBJ, OFF, STL, XYZ).
# Works both from the top-level project and from a scratch project that adds this folder.
find_package(spdlog REQUIRED)

set(SOMA_IO_SOURCES
    mesh_io.cpp
    mesh_writer.cpp
    obj_reader.cpp
    off_reader.cpp
    parse_util.cpp
    ply_reader.cpp
    stl_reader.cpp
    xyz_reader.cpp
    csv_records.cpp
    body_frame.cpp)

add_library(soma_io STATIC ${SOMA_IO_SOURCES})
target_include_directories(soma_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(soma_io PUBLIC spdlog::spdlog)
target_compile_features(soma_io PUBLIC cxx_std_17)
set_target_properties(soma_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
