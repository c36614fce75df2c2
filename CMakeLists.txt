cmake_minimum_required(VERSION 3.25)
project(beamgrasp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BEAMGRASP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BEAMGRASP_FUZZ "Also build the libFuzzer targets under fuzz/ (clang; implies BEAMGRASP_SANITIZE)" OFF)
if(BEAMGRASP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BEAMGRASP_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  set(BEAMGRASP_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
option(BEAMGRASP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BEAMGRASP_PYTHON "Build the Python module (pybind11) under build/python" ON)
# The libraries are static; the Python module is a shared object that links them all.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
option(BEAMGRASP_BUILD_BENCH "Build the Google Benchmark suite" ON)

# The whole project builds for baseline x86-64; only kernel files that name an ISA get more flags.
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(BEAMGRASP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Each library exposes only its own headers: build/include/STAGE/PATH links to the source's PATH (a
# folder or one header), so a library that includes a header of a library it does not link fails to
# compile. With no PATH, the folder of the stage's name ("engine"). Installed, the headers live under
# include/beamgrasp/ with the same spelling ("engine/grasp/grasp.hpp").
function(beamgrasp_expose_headers target stage)
  set(paths ${ARGN})
  if(NOT paths)
    set(paths ${stage})
  endif()
  set(root ${CMAKE_BINARY_DIR}/include/${stage})
  foreach(path ${paths})
    get_filename_component(parent ${root}/${path} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    if(NOT EXISTS ${root}/${path})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${path} ${root}/${path} SYMBOLIC)
    endif()
  endforeach()
  get_target_property(kind ${target} TYPE)
  if(kind STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  else()
    set(scope PUBLIC)
  endif()
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${root}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/beamgrasp>)
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(embree 3.13 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(xtl REQUIRED)      # must precede xsimd: xsimd's targets link xtl
find_package(xsimd REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(assimp REQUIRED)
find_package(Threads REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
# MuJoCo (Debian libmujoco-dev 2.2.2), the physics judge of simulated picks. Found by hand: the
# package's CMake config names qhull's headers, which nothing of ours includes.
# Aravis (Debian libaravis-dev), for GenICam cameras: optional, found through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARAVIS IMPORTED_TARGET aravis-0.8)
set(BEAMGRASP_HAVE_ARAVIS ${ARAVIS_FOUND})
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)

# The layers, each linking only those above it in this list: base (errors, the stopwatch), kernels,
# engine, io, eval (what needs the truth), robot (robot_link, robot, sim, runs), app.
add_library(beamgrasp_base INTERFACE)
beamgrasp_expose_headers(beamgrasp_base base)
add_subdirectory(kernels)
add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(eval)
add_subdirectory(robot)
add_subdirectory(app)
if(BEAMGRASP_PYTHON)
  # Debian's interpreter, whose NumPy and pytest the tests use, before any other python3 on PATH.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG REQUIRED)
  add_subdirectory(python)
endif()

# The package: `cmake --install build --prefix P` puts the libraries, headers, the program and its
# data (the arm's URDF, found beside the installed program) under P; find_package(beamgrasp) then
# gives beamgrasp::beamgrasp (every layer) and one target per layer (tests/package shows it).
add_library(beamgrasp_all INTERFACE)
target_link_libraries(beamgrasp_all INTERFACE beamgrasp_runs beamgrasp_sim beamgrasp_robot beamgrasp_robot_link
                                              beamgrasp_eval beamgrasp_io beamgrasp_engine beamgrasp_kernels beamgrasp_base)
set_target_properties(beamgrasp_all PROPERTIES EXPORT_NAME beamgrasp)
foreach(layer base kernels engine io eval robot_link robot sim runs)
  set_target_properties(beamgrasp_${layer} PROPERTIES EXPORT_NAME ${layer})
endforeach()
install(TARGETS beamgrasp_base beamgrasp_kernels beamgrasp_engine beamgrasp_io beamgrasp_eval beamgrasp_robot_link
                beamgrasp_robot beamgrasp_sim beamgrasp_runs beamgrasp_all
        EXPORT beamgraspTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS beamgrasp beamgrasp-controller-emulator RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(layer base kernels engine io eval robot)
  install(DIRECTORY ${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/beamgrasp/${layer} FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES robot/arm/crs_f3_like.urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/beamgrasp)
install(EXPORT beamgraspTargets NAMESPACE beamgrasp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/beamgrasp)
configure_package_config_file(cmake/beamgraspConfig.cmake.in ${CMAKE_BINARY_DIR}/beamgraspConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/beamgrasp)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/beamgraspConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/beamgraspConfig.cmake ${CMAKE_BINARY_DIR}/beamgraspConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/beamgrasp)

if(BEAMGRASP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(BEAMGRASP_FUZZ)
  add_subdirectory(fuzz)
endif()
if(BEAMGRASP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
