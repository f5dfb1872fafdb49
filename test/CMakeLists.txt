cmake_minimum_required(VERSION 3.16)
project(qavatar_system_tests NONE)

# System tests across packages and processes. They use the installed workspace (colcon puts
# every package's prefix on CMAKE_PREFIX_PATH), as a user's project would.
include(CTest)
if(BUILD_TESTING)
  set(results ${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME})
  # Package boundaries: an outside project that only wants the simulator must configure and
  # link without LibTorch, and one that only wants the learning library without Fast DDS.
  add_test(NAME boundary_sim_without_torch
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/boundaries/check_consumer.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/boundaries/sim_consumer ${CMAKE_BINARY_DIR}/sim_consumer
                   -DCMAKE_DISABLE_FIND_PACKAGE_Torch=ON)
  add_test(NAME boundary_core_without_dds
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/boundaries/check_consumer.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/boundaries/core_consumer ${CMAKE_BINARY_DIR}/core_consumer
                   -DCMAKE_DISABLE_FIND_PACKAGE_fastrtps=ON -DCMAKE_DISABLE_FIND_PACKAGE_fastcdr=ON)
  add_test(NAME boundary_sim_package_without_torch
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/boundaries/check_sim_package.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/../src/qavatar_sim ${CMAKE_BINARY_DIR}/sim_package)
  set_tests_properties(boundary_sim_without_torch boundary_core_without_dds boundary_sim_package_without_torch
                       PROPERTIES TIMEOUT 300)
endif()
