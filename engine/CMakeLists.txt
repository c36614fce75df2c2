# The pipeline stages over plain data. Depends on kernels. One folder a room, each including only
# the rooms before it: core (poses, cameras, meshes, rays), silhouette (II.C-D), carve (II.E),
# laser (II.F-G), model (the stream that runs them), grasp (III), observe (what the sensors saw,
# next views), pipeline (steps 3-7 for one capture as one call), scene (several objects on the table). What needs the truth is eval/, a
# library of its own above io.
add_library(beamgrasp_engine
  core/camera.cpp
  core/mesh.cpp
  core/pose.cpp
  core/printable_text.cpp
  core/process_memory.cpp
  core/raycast.cpp
  core/reprojection.cpp
  silhouette/centering.cpp
  silhouette/edges.cpp
  silhouette/object_extent.cpp
  silhouette/background_colour.cpp
  silhouette/silhouette.cpp
  silhouette/silhouette_boundary.cpp
  carve/beam_volume.cpp
  carve/skip_field.cpp
  carve/view_contour.cpp
  laser/combine.cpp
  laser/hole_evidence.cpp
  laser/laser.cpp
  laser/laser_carve.cpp
  laser/laser_evidence.cpp
  laser/stripe_reach.cpp
  model/model_mesh.cpp
  model/model_pipeline.cpp
  model/view_registration.cpp
  grasp/common_area.cpp
  grasp/grasp.cpp
  grasp/jaws.cpp
  grasp/neighbours.cpp
  grasp/pad_grasps.cpp
  grasp/patch_cast.cpp
  grasp/patches.cpp
  grasp/triangle_overlap.cpp
  observe/grasp_observation.cpp
  observe/next_views.cpp
  observe/surface_evidence.cpp
  observe/inward_excess.cpp
  pipeline/plan_capture.cpp
  scene/scene_objects.cpp
  scene/view_support.cpp
  scene/touching_split.cpp
  scene/footprint_neck.cpp
  scene/plan_scene.cpp
)
beamgrasp_expose_headers(beamgrasp_engine engine)
# OpenCV's imgcodecs and videoio are not linked: io/opencv_plugin.hpp loads them when needed.
target_link_libraries(beamgrasp_engine PUBLIC beamgrasp_kernels Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d TBB::tbb
                      spdlog::spdlog PRIVATE embree)
target_include_directories(beamgrasp_engine SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
