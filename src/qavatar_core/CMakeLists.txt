cmake_minimum_required(VERSION 3.16)
project(qavatar_core VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(QAVATAR_WARNINGS "-Wall;-Wextra;-Wpedantic" CACHE STRING "warning flags for our own code")

# --- Env API: header-only, depends on nothing ------------------------------------------------
add_library(qavatar_core_env INTERFACE)
target_include_directories(qavatar_core_env INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(qavatar_core_env INTERFACE cxx_std_17)
set_target_properties(qavatar_core_env PROPERTIES EXPORT_NAME env)
add_library(qavatar_core::env ALIAS qavatar_core_env)

# --- install and export -------------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION include)
install(TARGETS qavatar_core_env EXPORT qavatar_coreTargets)
install(EXPORT qavatar_coreTargets NAMESPACE qavatar_core:: DESTINATION share/qavatar_core/cmake)
configure_package_config_file(cmake/qavatar_coreConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/qavatar_coreConfig.cmake INSTALL_DESTINATION share/qavatar_core/cmake)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/qavatar_coreConfig.cmake DESTINATION share/qavatar_core/cmake)
install(FILES package.xml DESTINATION share/qavatar_core)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_executable(test_env test/test_env.cpp)
  target_link_libraries(test_env PRIVATE qavatar_core_env GTest::gtest_main)
  target_compile_options(test_env PRIVATE ${QAVATAR_WARNINGS})
  add_test(NAME test_env COMMAND test_env --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/test_env.gtest.xml)
endif()
