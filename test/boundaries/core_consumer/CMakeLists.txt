# An outside project that wants only the learning library: it must not need Fast DDS.
cmake_minimum_required(VERSION 3.16)
project(core_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(qavatar_core REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE qavatar_core::core)
