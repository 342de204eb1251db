# A project that uses an installed graindem exactly as a user's would.
cmake_minimum_required(VERSION 3.20)
project(graindem_downstream CXX)
find_package(graindem 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE graindem::graindem)
