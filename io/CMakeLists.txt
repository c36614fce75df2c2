# Captures, meshes, grasp files, images. Depends on engine.
add_library(beamgrasp_io
  json_fields.cpp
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
