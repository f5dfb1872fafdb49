cmake_minimum_required(VERSION 3.16)
project(qavatar_sim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(QAVATAR_WARNINGS "-Wall;-Wextra;-Wpedantic" CACHE STRING "warning flags for our own code")

find_package(qavatar_core REQUIRED)

install(FILES package.xml DESTINATION share/qavatar_sim)
