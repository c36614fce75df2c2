# The Python module `beamgrasp` (pybind11): the engine (load a capture, model, plan, stream a model)
# and `beamgrasp.sim`, the simulated workcell the reference robot bridge serves. Built into
# build/python/ (PYTHONPATH=build/python) and installed by the same `cmake --install` as the C++
# package, under PREFIX/lib/python3/dist-packages.
pybind11_add_module(beamgrasp_python MODULE module.cpp sim_module.cpp)
set_target_properties(beamgrasp_python PROPERTIES OUTPUT_NAME beamgrasp LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(beamgrasp_python PRIVATE beamgrasp_app_settings beamgrasp_runs beamgrasp_sim beamgrasp_robot
                                               beamgrasp_eval beamgrasp_io beamgrasp_engine)
install(TARGETS beamgrasp_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
target_compile_definitions(beamgrasp_python PRIVATE BEAMGRASP_VERSION="${PROJECT_VERSION}")
