# Hot kernels: scalar references (the specification) and xsimd variants chosen at run time.
# Depends on nothing of ours. The library builds for baseline x86-64; only the variant files get
# ISA flags, and every kernel file keeps the reference's rounding (-ffp-contract=off).
add_library(beamgrasp_kernels
  camera_project_ref.cpp
  carve_ref.cpp
  carve_skip_ref.cpp
  contour_carve_ref.cpp
  facet_group_ref.cpp
  stripe_ref.cpp
  dispatch.cpp
  isa_sse42.cpp
  isa_avx2.cpp
  isa_avx512.cpp
)
target_include_directories(beamgrasp_kernels PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(beamgrasp_kernels PRIVATE xsimd)
target_compile_options(beamgrasp_kernels PRIVATE -ffp-contract=off)
set_source_files_properties(isa_sse42.cpp PROPERTIES COMPILE_OPTIONS "-msse4.2")
set_source_files_properties(isa_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(isa_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512cd;-mavx512dq;-mavx512bw")
