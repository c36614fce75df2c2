# A project of your own on the installed engine: find_package(beamgrasp) and the imported target
# beamgrasp::beamgrasp. Build it with
#   cmake --install build --prefix /opt/beamgrasp
#   cmake -S examples/library -B /tmp/consumer -DCMAKE_PREFIX_PATH=/opt/beamgrasp && cmake --build /tmp/consumer
#   /tmp/consumer/stream_and_plan datasets/hexnut-tilted
# (tests/app/package_test.sh does exactly that).
cmake_minimum_required(VERSION 3.25)
project(beamgrasp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(beamgrasp 0.1 REQUIRED)
add_executable(stream_and_plan stream_and_plan.cpp)
target_link_libraries(stream_and_plan PRIVATE beamgrasp::beamgrasp)
