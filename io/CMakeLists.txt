# Captures, meshes, grasp files, images. Depends on engine.
add_library(beamgrasp_io
  json_fields.cpp
  png_codec.cpp
  opencv_plugin.cpp
  capture_io.cpp
  image_file.cpp
  output_folder.cpp
  input_file.cpp
  mesh_io.cpp
  grasp_io.cpp
  multiview_import.cpp
  colmap_import.cpp
  nerf_import.cpp
  run_report.cpp
  grasp_picture.cpp
)
beamgrasp_expose_headers(beamgrasp_io io)
target_link_libraries(beamgrasp_io PUBLIC beamgrasp_engine nlohmann_json::nlohmann_json PRIVATE assimp::assimp)
target_link_libraries(beamgrasp_io PRIVATE PNG::PNG ZLIB::ZLIB ${CMAKE_DL_LIBS})

# OpenCV's imgcodecs (every format but PNG) and videoio (cameras) as a plugin, loaded on first use:
# linked into the program they would load some 220 libraries into every run (opencv_plugin.hpp).
# It links OpenCV alone; the io library finds it in lib/beamgrasp/ of the prefix it runs from, or in
# the build tree.
add_library(beamgrasp_opencv_io MODULE plugin/opencv_io_plugin.cpp)
target_link_libraries(beamgrasp_opencv_io PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
target_include_directories(beamgrasp_opencv_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
set_target_properties(beamgrasp_opencv_io PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins
                                                     CXX_VISIBILITY_PRESET hidden)
add_dependencies(beamgrasp_io beamgrasp_opencv_io)
target_compile_definitions(beamgrasp_io PRIVATE BEAMGRASP_PLUGIN_BUILD_DIR="${CMAKE_BINARY_DIR}/plugins"
                                                BEAMGRASP_PLUGIN_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/beamgrasp"
                                                BEAMGRASP_PLUGIN_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
install(TARGETS beamgrasp_opencv_io LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/beamgrasp)
