# Hot kernels: scalar references (the specification) and, later, xsimd variants.
# Depends on nothing of ours.
add_library(beamgrasp_kernels
  camera_project_ref.cpp
  carve_ref.cpp
  facet_group_ref.cpp
)
target_include_directories(beamgrasp_kernels PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(beamgrasp_kernels PRIVATE -ffp-contract=off)
