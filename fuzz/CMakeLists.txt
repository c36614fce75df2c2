# libFuzzer targets (BEAMGRASP_FUZZ, clang): one per untrusted input the program reads.
# scripts/fuzz.sh builds and runs them from the seed corpora in fuzz/corpus/.
foreach(target capture_json config_readers image_mesh rapl)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE beamgrasp_robot_link beamgrasp_io beamgrasp_engine opencv_imgcodecs)
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
