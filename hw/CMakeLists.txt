# Acquisition: devices and virtual subjects with ground truth.
add_library(soma_hw STATIC phantoms.cpp)
target_include_directories(soma_hw PUBLIC ${PROJECT_SOURCE_DIR})
