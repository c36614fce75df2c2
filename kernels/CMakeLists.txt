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
  undistort_ref.cpp
  dispatch.cpp
)
beamgrasp_expose_headers(beamgrasp_kernels kernels)
target_link_libraries(beamgrasp_kernels PUBLIC beamgrasp_base PRIVATE xsimd)
target_compile_options(beamgrasp_kernels PRIVATE -ffp-contract=off)
# One source (isa_variant.cpp) compiled once per instruction set, each with its flags, namespace
# and xsimd architecture; the objects go into the kernels library.
foreach(isa sse42 avx2 avx512)
  add_library(beamgrasp_isa_${isa} OBJECT isa_variant.cpp)
  target_include_directories(beamgrasp_isa_${isa} PRIVATE ${PROJECT_SOURCE_DIR})  # kernels/ and base/ headers
  target_link_libraries(beamgrasp_isa_${isa} PRIVATE xsimd)
  target_compile_options(beamgrasp_isa_${isa} PRIVATE -ffp-contract=off)
  target_sources(beamgrasp_kernels PRIVATE $<TARGET_OBJECTS:beamgrasp_isa_${isa}>)
endforeach()
target_compile_options(beamgrasp_isa_sse42 PRIVATE -msse4.2)
target_compile_definitions(beamgrasp_isa_sse42 PRIVATE BEAMGRASP_ISA=sse42 "BEAMGRASP_ISA_ARCH=xsimd::sse4_2")
target_compile_options(beamgrasp_isa_avx2 PRIVATE -mavx2 -mfma)
target_compile_definitions(beamgrasp_isa_avx2 PRIVATE BEAMGRASP_ISA=avx2 "BEAMGRASP_ISA_ARCH=xsimd::fma3<xsimd::avx2>")
target_compile_options(beamgrasp_isa_avx512 PRIVATE -mavx512f -mavx512cd -mavx512dq -mavx512bw)
target_compile_definitions(beamgrasp_isa_avx512 PRIVATE BEAMGRASP_ISA=avx512 "BEAMGRASP_ISA_ARCH=xsimd::avx512bw")
