include(GoogleTest)
# The tests that need no simulator: in the whole suite, and the sanitizer subset below.
set(simulator_free_tests
  kernels/carve_test.cpp
  kernels/carve_variants_test.cpp
  kernels/carve_skip_test.cpp
  kernels/stripe_variants_test.cpp
  kernels/project_variants_test.cpp
  kernels/undistort_variants_test.cpp
  kernels/pencil_variants_test.cpp
  engine/footprint_neck_test.cpp
  io/capture_io_test.cpp
  io/png_codec_test.cpp
  io/multiview_import_test.cpp
  io/colmap_nerf_import_test.cpp
  io/run_report_test.cpp
  io/output_folder_test.cpp
  robot/serial_driver_test.cpp
  robot/bridge_link_test.cpp
)
add_executable(beamgrasp_tests
  engine/pose_test.cpp
  engine/laser_test.cpp
  engine/laser_carve_test.cpp
  engine/camera_test.cpp
  engine/triangle_overlap_test.cpp
  engine/common_area_test.cpp
  engine/model_test.cpp
  engine/silhouette_test.cpp
  engine/background_colour_test.cpp
  engine/contour_carve_test.cpp
  engine/subpixel_boundary_test.cpp
  engine/real_set_test.cpp
  engine/grasp_test.cpp
  engine/patch_cast_test.cpp
  engine/pad_grasps_test.cpp
  engine/patches_test.cpp
  engine/table_clearance_test.cpp
  engine/leave_one_out_test.cpp
  engine/voxel_peer_test.cpp
  engine/surface_evidence_test.cpp
  engine/grasp_observation_test.cpp
  engine/view_registration_test.cpp
  ${simulator_free_tests}
  robot/sim_rig_test.cpp
  robot/kinematics_test.cpp
  robot/calibration_test.cpp
  robot/cycle_test.cpp
  robot/physics_hold_test.cpp
  robot/sim_run_test.cpp
  robot/motion_test.cpp
  robot/next_views_test.cpp
  robot/next_views_bound_test.cpp
  robot/scene_test.cpp
  robot/video_camera_test.cpp
)
target_link_libraries(beamgrasp_tests PRIVATE beamgrasp_runs beamgrasp_sim beamgrasp_eval beamgrasp_robot beamgrasp_io beamgrasp_engine
                                              opencv_imgcodecs opencv_videoio PNG::PNG GTest::gtest_main)
target_include_directories(beamgrasp_tests PRIVATE ${PROJECT_SOURCE_DIR})  # tests/ helpers
target_compile_definitions(beamgrasp_tests PRIVATE BEAMGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(beamgrasp_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The allocator's settings are the process's: their test runs in a process of its own, where glibc's
# defaults are untouched by any other test's allocations.
add_executable(beamgrasp_memory_tests engine/process_memory_test.cpp)
target_link_libraries(beamgrasp_memory_tests PRIVATE beamgrasp_engine GTest::gtest_main)
target_include_directories(beamgrasp_memory_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(beamgrasp_memory_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# The sanitizer subset (scripts/sanitize.sh): the kernels, the readers, the serial driver, one
# model and plan, without the simulator, so that an ASan + UBSan build of it fits in CI.
if(BEAMGRASP_SANITIZE)
  add_executable(beamgrasp_sanitize_tests ${simulator_free_tests} sanitize/model_and_plan_test.cpp)
  target_link_libraries(beamgrasp_sanitize_tests PRIVATE beamgrasp_robot_link beamgrasp_io beamgrasp_engine opencv_imgcodecs
                        PNG::PNG GTest::gtest_main)
  target_include_directories(beamgrasp_sanitize_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(beamgrasp_sanitize_tests PRIVATE BEAMGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The bundled captures pass an independent reader of the spec.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME bundled_captures_follow_the_spec
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_capture.py
                 ${PROJECT_SOURCE_DIR}/datasets/hexnut-flat ${PROJECT_SOURCE_DIR}/datasets/hexnut-tilted
                 ${PROJECT_SOURCE_DIR}/datasets/bracket-flat ${PROJECT_SOURCE_DIR}/datasets/bracket-tilted)
# The engine's rooms include only the rooms before them (the libraries' layering the build enforces).
add_test(NAME engine_rooms_include_only_earlier_rooms
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_rooms.py ${PROJECT_SOURCE_DIR})
# A capture rendered from a mesh file by the program itself passes it too, and bad usage exits 2.
add_test(NAME capture_cli_from_mesh_file
         COMMAND ${CMAKE_COMMAND} -DBEAMGRASP=$<TARGET_FILE:beamgrasp> -DPYTHON=${Python3_EXECUTABLE}
                 -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli-capture
                 -P ${PROJECT_SOURCE_DIR}/tests/app/capture_cli_test.cmake)
add_test(NAME model_cli_on_a_bundled_capture
         COMMAND ${CMAKE_COMMAND} -DBEAMGRASP=$<TARGET_FILE:beamgrasp> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli-model -P ${PROJECT_SOURCE_DIR}/tests/app/model_cli_test.cmake)
add_test(NAME plan_cli_on_a_bundled_capture
         COMMAND ${CMAKE_COMMAND} -DBEAMGRASP=$<TARGET_FILE:beamgrasp> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli-plan -P ${PROJECT_SOURCE_DIR}/tests/app/plan_cli_test.cmake)
# The whole cycle from the command line: calibrate, run on the simulated workcell, run over the
# serial line against the controller emulator, a controller lost mid-run, bad usage and input.
add_test(NAME run_cli_whole_cycle
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/run_cli_test.sh $<TARGET_FILE:beamgrasp>
                 $<TARGET_FILE:beamgrasp-controller-emulator> ${CMAKE_CURRENT_BINARY_DIR}/cli-run)
set_tests_properties(run_cli_whole_cycle PROPERTIES TIMEOUT 900)
# Several objects on the table: run --objects clears it, run.json and the attempts' folders, eval --scene-size.
add_test(NAME scene_cli_clear_the_table
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/scene_cli_test.sh $<TARGET_FILE:beamgrasp> ${CMAKE_CURRENT_BINARY_DIR}/cli-scene)
set_tests_properties(scene_cli_clear_the_table PROPERTIES TIMEOUT 900)
# The pick as a measured rate: a small evaluation grid on the simulated workcell must all hold.
add_test(NAME eval_cli_small_grid
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/eval_cli_test.sh $<TARGET_FILE:beamgrasp> ${CMAKE_CURRENT_BINARY_DIR}/cli-eval)
set_tests_properties(eval_cli_small_grid PROPERTIES TIMEOUT 900)
# The installable package: cmake --install, find_package(beamgrasp) from another project, and the
# installed program moved away from the trees.
add_test(NAME package_install_and_consume
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/package_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/package)
set_tests_properties(package_install_and_consume PROPERTIES TIMEOUT 900)
# beamgrasp bench names the paper's time for the object it times, and none for other objects.
add_test(NAME bench_cli_paper_times
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/bench_cli_test.sh $<TARGET_FILE:beamgrasp> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli-bench)
# Hostile but fair input: NaN options, limits, bad paths and files, output folders, random kills.
add_test(NAME hostile_input_cli
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/hostile_input_test.sh $<TARGET_FILE:beamgrasp> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli-hostile)
set_tests_properties(hostile_input_cli PROPERTIES TIMEOUT 600)
# The second hostile round: one probe per defect, each checking the exit status, the message, the
# time, the peak memory and that the folder around --out is unchanged (tests/app/probe.py).
add_test(NAME hostile_round2_cli
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/hostile_round2_test.sh $<TARGET_FILE:beamgrasp> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli-hostile2)
set_tests_properties(hostile_round2_cli PROPERTIES TIMEOUT 900)
# Real multi-view sets in (the Middlebury dino when ../shared is here): import, loo, model --debug.
add_test(NAME import_loo_cli_real_set
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/import_loo_cli_test.sh $<TARGET_FILE:beamgrasp> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli-import)
set_tests_properties(import_loo_cli_real_set PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
# The Python module (pytest, Debian's python3-pytest) and the robot bridge's whole cycle over the
# reference bridge, which serves the simulated workcell through that module.
if(BEAMGRASP_PYTHON)
  add_test(NAME python_module
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python_module PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:beamgrasp_python>;BEAMGRASP_BIN=$<TARGET_FILE:beamgrasp>;BEAMGRASP_SOURCE=${PROJECT_SOURCE_DIR}")
  add_test(NAME bridge_cli_whole_cycle
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/bridge_cli_test.sh $<TARGET_FILE:beamgrasp> ${Python_EXECUTABLE}
                   $<TARGET_FILE_DIR:beamgrasp_python> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-bridge)
  set_tests_properties(bridge_cli_whole_cycle PROPERTIES TIMEOUT 900)
  # The README's first way to use a real rig: beamgrasp views, the user's script, beamgrasp plan.
  add_test(NAME views_cli_any_arm
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/views_cli_test.sh $<TARGET_FILE:beamgrasp> ${Python_EXECUTABLE}
                   $<TARGET_FILE_DIR:beamgrasp_python> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-views)
  set_tests_properties(views_cli_any_arm PROPERTIES TIMEOUT 900)
  set_tests_properties(package_install_and_consume PROPERTIES ENVIRONMENT "PYTHON=${Python_EXECUTABLE}")
endif()
# GenICam through Aravis: the cycle's frames from a fake GigE Vision camera on the loopback (one at
# a time on a machine: GVCP's port there).
if(BEAMGRASP_HAVE_ARAVIS)
  add_test(NAME aravis_cli_gige_camera
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/aravis_cli_test.sh $<TARGET_FILE:beamgrasp> ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-aravis)
  set_tests_properties(aravis_cli_gige_camera PROPERTIES TIMEOUT 900 RESOURCE_LOCK gige_loopback)
endif()
