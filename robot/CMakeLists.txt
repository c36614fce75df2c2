# Kinematics, the simulated rig, the serial driver. Depends on engine and io.
add_library(beamgrasp_robot
  sim/objects.cpp
  sim/renderer.cpp
  sim/rig.cpp
  serial/line_transport.cpp
  serial/rapl.cpp
)
target_include_directories(beamgrasp_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(beamgrasp_robot PUBLIC beamgrasp_engine beamgrasp_io Threads::Threads PRIVATE TBB::tbb util)
