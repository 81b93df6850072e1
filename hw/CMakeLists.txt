# Acquisition: devices and virtual subjects with ground truth.
add_library(soma_hw STATIC subjects/makehuman_rig.cpp subjects/body_volume.cpp scanner/scanner.cpp
  phantoms.cpp subjects/body.cpp subjects/body_landmarks.cpp subjects/body_presets.cpp subjects/ansur.cpp subjects/ansur_table.cpp subjects/mesh_subjects.cpp
  scanner/scan_statistics.cpp scanner/scan_export.cpp)
target_include_directories(soma_hw PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soma_hw PUBLIC soma_geometry soma_io soma_vdb OpenVDB::openvdb TBB::tbb Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
# Analytic humanoid with closed-form trunk profiles (segment/measure tests).
target_sources(soma_hw PRIVATE humanoid_phantom.cpp)
soma_use_pch(soma_hw)
