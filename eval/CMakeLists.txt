# What needs the truth: the model against the true mesh, the grasp against the true object, the
# patches against the true faces, and leave-one-out reprojection on real sets. Only the simulator
# (robot/sim), the whole runs (robot/runs) and the program's `eval`, `loo` and `--eval` link it:
# the engine and the robot's cycle never see the truth.
add_library(beamgrasp_eval
  evaluate.cpp
  face_coverage.cpp
  grasp_eval.cpp
  leave_one_out.cpp
  voxel_peer.cpp
)
beamgrasp_expose_headers(beamgrasp_eval eval)
target_link_libraries(beamgrasp_eval PUBLIC beamgrasp_engine)
