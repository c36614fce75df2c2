# The robot in four libraries, each linking only those before it, each exposing only its own
# headers (a cross include fails to compile):
#   robot_link  the controller link (transport, RAPL driver) and the rig's calibration file: what the
#               serial tests, the sanitizer subset and the fuzz targets need without the simulator;
#   robot       kinematics, motion, the device interfaces, the serial robot, the cycle's sequences;
#   sim         the simulated workcell (world, renderer, devices, physics judge, objects); it judges
#               picks against the truth, so it links eval;
#   runs        one whole cycle on the simulated workcell, a controller or a robot bridge, and its
#               run folder.
add_library(beamgrasp_robot_link
  serial/line_transport.cpp
  serial/rapl.cpp
  serial/pose6.cpp
  bridge/bridge_link.cpp
  rig_calibration.cpp
)
beamgrasp_expose_headers(beamgrasp_robot_link robot_link robot/serial robot/bridge/bridge_link.hpp robot/rig_calibration.hpp)
target_link_libraries(beamgrasp_robot_link PUBLIC beamgrasp_engine beamgrasp_io Threads::Threads nlohmann_json::nlohmann_json
                      PRIVATE util)

add_library(beamgrasp_robot
  interfaces.cpp
  serial/serial_robot.cpp
  bridge/bridge_devices.cpp
  arm/kinematics.cpp
  acquisition_plan.cpp
  view_candidates.cpp
  motion.cpp
  cycle/acquire.cpp
  cycle/pick.cpp
  cycle/calibrate_rig.cpp
  cycle/calibration_fits.cpp
  cycle/run_cycle.cpp
  cycle/scene_cycle.cpp
  cycle/aimed_sweeps.cpp
  cycle/extra_views.cpp
  cycle/views_plan.cpp
  video_camera.cpp
  aravis_camera.cpp
)
beamgrasp_expose_headers(beamgrasp_robot robot robot/arm robot/cycle robot/bridge/bridge_devices.hpp robot/interfaces.hpp robot/motion.hpp
                         robot/acquisition_plan.hpp robot/view_candidates.hpp robot/video_camera.hpp robot/aravis_camera.hpp)
target_link_libraries(beamgrasp_robot PUBLIC beamgrasp_robot_link beamgrasp_engine beamgrasp_io Threads::Threads
                      PRIVATE TBB::tbb)
target_include_directories(beamgrasp_robot SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
target_link_libraries(beamgrasp_robot PRIVATE ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES})
target_compile_definitions(beamgrasp_robot PRIVATE BEAMGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           BEAMGRASP_VERSION="${PROJECT_VERSION}")

add_library(beamgrasp_sim
  sim/object_meshes.cpp
  sim/renderer.cpp
  sim/pad_look.cpp
  sim/capture_renderer.cpp
  sim/world.cpp
  sim/devices.cpp
  sim/workcell.cpp
  sim/object_set.cpp
  sim/solids.cpp
  sim/household_set.cpp
  sim/physics_hold.cpp
  sim/scene_layout.cpp
  sim/auto_views.cpp
  sim/gige_camera.cpp
)
beamgrasp_expose_headers(beamgrasp_sim sim robot/sim)
target_link_libraries(beamgrasp_sim PUBLIC beamgrasp_robot beamgrasp_eval PRIVATE TBB::tbb ${MUJOCO_LIBRARY})
target_include_directories(beamgrasp_sim SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
# GenICam cameras (Debian's libaravis-dev): AravisCamera, and the simulated camera behind GigE Vision.
if(BEAMGRASP_HAVE_ARAVIS)
  foreach(lib beamgrasp_robot beamgrasp_sim)
    target_link_libraries(${lib} PRIVATE PkgConfig::ARAVIS)
    target_compile_definitions(${lib} PRIVATE BEAMGRASP_HAVE_ARAVIS)
  endforeach()
endif()

add_library(beamgrasp_runs
  runs/run_outcome.cpp
  runs/sim_run.cpp
  runs/scene_run.cpp
  runs/scene_run_folder.cpp
  runs/serial_run.cpp
  runs/bridge_run.cpp
  runs/host_arm.cpp
  runs/run_folder.cpp
)
beamgrasp_expose_headers(beamgrasp_runs runs robot/runs)
target_link_libraries(beamgrasp_runs PUBLIC beamgrasp_sim beamgrasp_robot beamgrasp_eval PRIVATE TBB::tbb)
