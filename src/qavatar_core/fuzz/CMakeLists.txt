# The checkpoint reader's fuzz target (scripts/fuzz builds this with clang and libFuzzer). It
# compiles the LibTorch-free sources it needs directly, so it needs no LibTorch.
cmake_minimum_required(VERSION 3.16)
project(qavatar_core_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ZLIB REQUIRED)
add_executable(fuzz_checkpoint fuzz_checkpoint.cpp ../src/io/checkpoint.cpp
               ../src/rl/replay_buffer.cpp)
target_include_directories(fuzz_checkpoint PRIVATE ../include)
target_link_libraries(fuzz_checkpoint PRIVATE ZLIB::ZLIB)
target_link_options(fuzz_checkpoint PRIVATE -fsanitize=fuzzer)

# What a policy node does with a PolicyWeights sample past the CDR decoder: from_message and
# the Eigen actor. Needs the generated message types: qavatar_msgs as a subproject, of which
# only the type library is built (EXCLUDE_FROM_ALL).
find_package(Eigen3 REQUIRED NO_MODULE)
set(BUILD_TESTING OFF CACHE BOOL "" FORCE)
add_subdirectory(../../qavatar_msgs qavatar_msgs EXCLUDE_FROM_ALL)
add_executable(fuzz_policy_weights fuzz_policy_weights.cpp ../src/inference/eigen_actor.cpp)
target_include_directories(fuzz_policy_weights PRIVATE ../include ../nodes)
target_link_libraries(fuzz_policy_weights PRIVATE qavatar_msgs_base qavatar_msgs_types
                      Eigen3::Eigen)
target_link_options(fuzz_policy_weights PRIVATE -fsanitize=fuzzer)
