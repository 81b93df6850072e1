# remesh.*: watertight surfaces from cleaned scans. CGAL stays in cgal_tools.cpp (Poisson,
# normals, isotropic remeshing, self-intersection test); OpenVDB in level_set_remesh.cpp.
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)
soma_node_family(remesh
  SOURCES cgal_tools.cpp level_set_remesh.cpp remesh_common.cpp fidelity.cpp remesh_nodes.cpp surface_quality.cpp
  LINK soma_geometry soma_vdb soma_io TBB::tbb
  PRIVATE CGAL::CGAL CGAL::Eigen3_support)
if(SOMA_SANITIZE)
  # CGAL's Poisson_reconstruction_function::Cell_hint::get() binds a reference to a null cell
  # (Poisson_reconstruction_function.h:265) before converting it back to a handle: UB in the
  # library header, harmless in practice. Exempt this one CGAL translation unit from -fsanitize=null.
  set_source_files_properties(cgal_tools.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=null)
endif()
