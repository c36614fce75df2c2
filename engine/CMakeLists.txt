# The pipeline stages over plain data. Depends on kernels.
add_library(beamgrasp_engine
  pose.cpp
  printable_text.cpp
  camera.cpp
  mesh.cpp
  raycast.cpp
  centering.cpp
  laser.cpp
  silhouette.cpp
  process_memory.cpp
  hole_evidence.cpp
  reprojection.cpp
  leave_one_out.cpp
  beam_volume.cpp
  silhouette_boundary.cpp
  contour_carve.cpp
  skip_field.cpp
  combine.cpp
  laser_carve.cpp
  model_mesh.cpp
  model_pipeline.cpp
  evaluate.cpp
  patches.cpp
  patch_cast.cpp
  grasp.cpp
  pad_grasps.cpp
  triangle_overlap.cpp
  common_area.cpp
  grasp_eval.cpp
  face_coverage.cpp
  surface_evidence.cpp
  next_views.cpp
  grasp_observation.cpp
  view_registration.cpp
)
beamgrasp_expose_headers(beamgrasp_engine engine)
target_link_libraries(beamgrasp_engine PUBLIC beamgrasp_kernels Eigen3::Eigen ${OpenCV_LIBS} TBB::tbb
                      spdlog::spdlog PRIVATE embree)
target_include_directories(beamgrasp_engine SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
