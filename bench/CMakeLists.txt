add_executable(beamgrasp_bench main.cpp carve_bench.cpp pipeline_bench.cpp)
target_link_libraries(beamgrasp_bench PRIVATE beamgrasp_io beamgrasp_engine benchmark::benchmark)
target_include_directories(beamgrasp_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(beamgrasp_bench PRIVATE BEAMGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A diagnostic, not a benchmark: the model's surface against the silhouettes, printed per view.
add_executable(beamgrasp_surface_offsets surface_offsets.cpp)
target_link_libraries(beamgrasp_surface_offsets PRIVATE beamgrasp_sim beamgrasp_engine)
