# The sparse-volume toolkit: usable without the graph. Heavy OpenVDB tools stay in these few
# translation units (the slowest first). Fast marching, minimal paths, Hessian and vesselness.
add_library(soma_vdb STATIC apt_fourier_sum.cpp apt_direct_sum.cpp area_projection.cpp surface_samples.cpp apt_closed_forms.cpp vesselness.cpp fast_marching.cpp filter.cpp grid_io.cpp mesh_volume.cpp)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(soma_vdb PRIVATE Eigen3::Eigen)
target_include_directories(soma_vdb PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_vdb PUBLIC soma_geometry OpenVDB::openvdb TBB::tbb)
soma_use_pch(soma_vdb)
# FFTW: the Fourier route of the kernel sums (apt_fourier_sum.cpp). Debian ships no
# CMake target with the threads library, so both come from pkg-config and find_library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3 fftw3f)
find_library(FFTW3_THREADS_LIBRARY fftw3_threads REQUIRED HINTS ${FFTW3_LIBRARY_DIRS})
find_library(FFTW3F_THREADS_LIBRARY fftw3f_threads REQUIRED HINTS ${FFTW3_LIBRARY_DIRS})
target_link_libraries(soma_vdb PRIVATE ${FFTW3_THREADS_LIBRARY} ${FFTW3F_THREADS_LIBRARY} PkgConfig::FFTW3)
