# The controller link (transport, RAPL driver and emulator) and the calibration file: what the
# serial tests, the sanitizer subset and the fuzz targets need without the simulator.
add_library(beamgrasp_robot_link
  serial/line_transport.cpp
  serial/rapl.cpp
  serial/pose6.cpp
  calibration.cpp
)
beamgrasp_expose_headers(beamgrasp_robot_link robot)
target_link_libraries(beamgrasp_robot_link PUBLIC beamgrasp_engine beamgrasp_io Threads::Threads PRIVATE util)

# Kinematics, the simulated rig, the serial robot, the cycle. Depends on engine and io.
add_library(beamgrasp_robot
  sim/objects.cpp
  sim/renderer.cpp
  sim/rig.cpp
  serial/serial_robot.cpp
  arm/kinematics.cpp
  acquisition_plan.cpp
  view_candidates.cpp
  motion.cpp
  sim/world.cpp
  sim/devices.cpp
  sim/workcell.cpp
  cycle/acquire.cpp
  cycle/pick.cpp
  cycle/calibrate.cpp
  cycle/run_cycle.cpp
  cycle/serial_run.cpp
  cycle/run_folder.cpp
  cycle/extra_views.cpp
  sim/object_set.cpp
  sim/physics_hold.cpp
  sim/sim_run.cpp
  sim/auto_views.cpp
  video_camera.cpp
)
beamgrasp_expose_headers(beamgrasp_robot robot)
target_link_libraries(beamgrasp_robot PUBLIC beamgrasp_robot_link beamgrasp_engine beamgrasp_io Threads::Threads PRIVATE TBB::tbb util ${MUJOCO_LIBRARY})
target_include_directories(beamgrasp_robot SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_include_directories(beamgrasp_robot SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
target_link_libraries(beamgrasp_robot PRIVATE ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES})
target_compile_definitions(beamgrasp_robot PRIVATE BEAMGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
