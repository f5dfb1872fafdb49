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
