# The modelling options' meaning, shared with the Python module (python/).
add_library(beamgrasp_app_settings STATIC model_settings.cpp)
target_link_libraries(beamgrasp_app_settings PUBLIC beamgrasp_robot beamgrasp_engine)
target_include_directories(beamgrasp_app_settings PUBLIC ${PROJECT_SOURCE_DIR})  # app/ headers
set_target_properties(beamgrasp_app_settings PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(beamgrasp main.cpp cmd_capture.cpp cmd_model.cpp cmd_plan.cpp cmd_run.cpp cmd_views.cpp cmd_calibrate.cpp cmd_bench.cpp
               cmd_eval.cpp cmd_import.cpp cmd_loo.cpp debug_pictures.cpp eval_report.cpp eval_scenes.cpp model_outputs.cpp
               option_checks.cpp model_options.cpp success_plot.cpp)
target_link_libraries(beamgrasp PRIVATE beamgrasp_app_settings beamgrasp_runs beamgrasp_sim beamgrasp_eval beamgrasp_robot beamgrasp_io beamgrasp_engine
                                        CLI11::CLI11 spdlog::spdlog)
target_include_directories(beamgrasp PRIVATE ${PROJECT_SOURCE_DIR})  # app/ headers
add_executable(beamgrasp-controller-emulator controller_emulator.cpp)
target_link_libraries(beamgrasp-controller-emulator PRIVATE beamgrasp_sim beamgrasp_robot)
