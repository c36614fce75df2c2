include(GoogleTest)
add_executable(beamgrasp_tests
  engine/pose_test.cpp
  engine/laser_test.cpp
  io/capture_io_test.cpp
  robot/sim_rig_test.cpp
)
target_link_libraries(beamgrasp_tests PRIVATE beamgrasp_robot beamgrasp_io beamgrasp_engine GTest::gtest_main)
target_compile_definitions(beamgrasp_tests PRIVATE BEAMGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(beamgrasp_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
