# A project outside beamgrasp that uses the installed package: find_package(beamgrasp) and the
# imported target beamgrasp::beamgrasp (tests/app/package_test.sh builds and runs it).
cmake_minimum_required(VERSION 3.25)
project(beamgrasp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(beamgrasp 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE beamgrasp::beamgrasp)
