# An outside project that wants only the simulator: it must not need LibTorch.
cmake_minimum_required(VERSION 3.16)
project(sim_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(qavatar_sim REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE qavatar_sim::sim)
