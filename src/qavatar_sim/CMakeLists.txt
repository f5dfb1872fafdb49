cmake_minimum_required(VERSION 3.16)
project(qavatar_sim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(QAVATAR_WARNINGS "-Wall;-Wextra;-Wpedantic" CACHE STRING "warning flags for our own code")

# The Env API only (no LibTorch); base for the library, runtime for sim_node.
find_package(qavatar_core REQUIRED COMPONENTS env)
find_package(qavatar_msgs REQUIRED COMPONENTS base runtime)
find_package(mujoco REQUIRED)
include(cmake/mujoco_include_fix.cmake)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # `qavatar envs --json`
include(GNUInstallDirs)

set(QAVATAR_SIM_INSTALLED_MODELS ${CMAKE_INSTALL_PREFIX}/share/qavatar_sim/models)

# --- the robot table alone (joint names, limits; no MuJoCo): for drivers and checkers --------
add_library(qavatar_sim_robots src/robots.cpp)
target_include_directories(qavatar_sim_robots PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(qavatar_sim_robots PUBLIC qavatar_msgs::base)
target_compile_options(qavatar_sim_robots PRIVATE ${QAVATAR_WARNINGS})
add_library(qavatar_sim::robots ALIAS qavatar_sim_robots)
set_target_properties(qavatar_sim_robots PROPERTIES EXPORT_NAME robots)

# --- the arm face on DDS (robot state out, commands in, watchdog; no MuJoCo): what sim_node,
# mock_arm_node and a real-arm driver publish their arm with --------------------------------
add_library(qavatar_sim_arm_face src/arm_face.cpp)
target_link_libraries(qavatar_sim_arm_face PUBLIC qavatar_sim_robots qavatar_msgs::runtime)
target_compile_options(qavatar_sim_arm_face PRIVATE ${QAVATAR_WARNINGS})
add_library(qavatar_sim::arm_face ALIAS qavatar_sim_arm_face)
set_target_properties(qavatar_sim_arm_face PROPERTIES EXPORT_NAME arm_face)

# --- library: models, arm layer, controllers, tasks, registry (no DDS, no LibTorch) ----------
add_library(qavatar_sim
  src/scene.cpp
  src/arm.cpp
  src/controllers/joint_velocity_controller.cpp
  src/controllers/gripper_controller.cpp
  src/tasks/task_config.cpp
  src/tasks/sim_env.cpp
  src/tasks/door.cpp
  src/tasks/wipe.cpp
  src/registry.cpp)
target_include_directories(qavatar_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(qavatar_sim PUBLIC qavatar_sim_robots qavatar_core::env qavatar_msgs::base
                      mujoco::mujoco)
target_compile_options(qavatar_sim PRIVATE ${QAVATAR_WARNINGS})
# Where the models are found at run time (overridable with $QAVATAR_SIM_MODELS).
target_compile_definitions(qavatar_sim PRIVATE QAVATAR_SIM_MODELS_DIR="${QAVATAR_SIM_INSTALLED_MODELS}")
add_library(qavatar_sim::sim ALIAS qavatar_sim)
set_target_properties(qavatar_sim PROPERTIES EXPORT_NAME sim)

# --- tools ----------------------------------------------------------------------------------
add_executable(qavatar_sim_envs tools/envs.cpp)
target_link_libraries(qavatar_sim_envs PRIVATE qavatar_sim nlohmann_json::nlohmann_json)
target_compile_options(qavatar_sim_envs PRIVATE ${QAVATAR_WARNINGS})
set_target_properties(qavatar_sim_envs PROPERTIES OUTPUT_NAME envs)

find_package(glfw3 REQUIRED)
find_package(PNG REQUIRED)
add_executable(qavatar_sim_render tools/render.cpp tools/png_writer.cpp)
target_link_libraries(qavatar_sim_render PRIVATE qavatar_sim glfw PNG::PNG)
target_compile_options(qavatar_sim_render PRIVATE ${QAVATAR_WARNINGS})
set_target_properties(qavatar_sim_render PROPERTIES OUTPUT_NAME render)

# --- sim_node: the only target here that links DDS ------------------------------------------
add_executable(sim_node
  nodes/sim_node/sim_node.cpp
  nodes/sim_node/sim_node_config.cpp
  nodes/sim_node/sim_node_stats.cpp
  nodes/sim_node/task_face.cpp
  nodes/sim_node/transition_sender.cpp
  nodes/sim_node/learner_link.cpp)
target_link_libraries(sim_node PRIVATE qavatar_sim qavatar_sim_arm_face)
target_compile_options(sim_node PRIVATE ${QAVATAR_WARNINGS})

# --- the real-arm driver contract (docs/real_arm.md): a mock driver and its checker, no MuJoCo -
add_executable(mock_arm_node nodes/mock_arm_node.cpp)
target_link_libraries(mock_arm_node PRIVATE qavatar_sim_arm_face)
target_compile_options(mock_arm_node PRIVATE ${QAVATAR_WARNINGS})
add_executable(qavatar_sim_driver_check tools/driver_check.cpp)
target_link_libraries(qavatar_sim_driver_check PRIVATE qavatar_sim_robots qavatar_msgs::runtime)
target_compile_options(qavatar_sim_driver_check PRIVATE ${QAVATAR_WARNINGS})
set_target_properties(qavatar_sim_driver_check PROPERTIES OUTPUT_NAME driver-check)

# --- benchmark ------------------------------------------------------------------------------
add_executable(bench_env_step bench/env_step.cpp)
target_link_libraries(bench_env_step PRIVATE qavatar_sim nlohmann_json::nlohmann_json)
target_compile_options(bench_env_step PRIVATE ${QAVATAR_WARNINGS})

# --- install and export ---------------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION include)
install(DIRECTORY models/ DESTINATION share/qavatar_sim/models)
install(DIRECTORY config/ DESTINATION share/qavatar_sim/config)
install(TARGETS qavatar_sim_robots qavatar_sim_arm_face qavatar_sim EXPORT qavatar_simTargets
        LIBRARY DESTINATION lib ARCHIVE DESTINATION lib RUNTIME DESTINATION bin)
install(TARGETS qavatar_sim_envs qavatar_sim_render qavatar_sim_driver_check
        DESTINATION lib/qavatar/verbs)
install(TARGETS sim_node mock_arm_node DESTINATION lib/qavatar_sim)
# Also as a verb: `qavatar sim -p task:=door -p robot:=ur5e ...`.
install(PROGRAMS $<TARGET_FILE:sim_node> DESTINATION lib/qavatar/verbs RENAME sim)
install(PROGRAMS $<TARGET_FILE:mock_arm_node> DESTINATION lib/qavatar/verbs RENAME mock-arm)
install(TARGETS bench_env_step DESTINATION lib/qavatar/bench)
install(EXPORT qavatar_simTargets NAMESPACE qavatar_sim:: DESTINATION share/qavatar_sim/cmake)
configure_package_config_file(cmake/qavatar_simConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/qavatar_simConfig.cmake INSTALL_DESTINATION share/qavatar_sim/cmake)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/qavatar_simConfig.cmake cmake/mujoco_include_fix.cmake
        DESTINATION share/qavatar_sim/cmake)
install(FILES package.xml DESTINATION share/qavatar_sim)

# --- tests ----------------------------------------------------------------------------------
include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_package(Eigen3 REQUIRED NO_MODULE)
  foreach(t test_models test_envs test_tasks test_door test_arm test_robosuite_facts
                    test_version2_factors)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE qavatar_sim Eigen3::Eigen GTest::gtest_main)
    target_compile_options(${t} PRIVATE ${QAVATAR_WARNINGS})
    target_compile_definitions(${t} PRIVATE QAVATAR_SIM_SOURCE_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/models")
    add_test(NAME ${t} COMMAND ${t} --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/${t}.gtest.xml)
    set_tests_properties(${t} PROPERTIES TIMEOUT 120)
  endforeach()
  add_executable(test_arm_face test/test_arm_face.cpp)
  target_link_libraries(test_arm_face PRIVATE qavatar_sim_arm_face GTest::gtest_main)
  target_compile_options(test_arm_face PRIVATE ${QAVATAR_WARNINGS})
  add_test(NAME test_arm_face COMMAND test_arm_face --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/test_arm_face.gtest.xml)
  set_tests_properties(test_arm_face PROPERTIES TIMEOUT 60)
  # The sim node's header-only units (in nodes/sim_node/): the transition queue, the action
  # admission.
  foreach(t test_transition_queue test_action_admission)
    add_executable(${t} test/${t}.cpp)
    target_include_directories(${t} PRIVATE nodes/sim_node)
    target_link_libraries(${t} PRIVATE GTest::gtest_main)
    target_compile_options(${t} PRIVATE ${QAVATAR_WARNINGS})
    add_test(NAME ${t} COMMAND ${t}
             --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/${t}.gtest.xml)
  endforeach()
  # sim_node over DDS: the test process is the scripted policy.
  add_executable(test_sim_node test/test_sim_node.cpp)
  target_link_libraries(test_sim_node PRIVATE qavatar_sim qavatar_msgs::runtime qavatar_msgs::testing
                        GTest::gtest_main)
  target_compile_options(test_sim_node PRIVATE ${QAVATAR_WARNINGS})
  target_compile_definitions(test_sim_node PRIVATE
    QAVATAR_SIM_SOURCE_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/models"
    QAVATAR_SIM_NODE="$<TARGET_FILE:sim_node>"
    QAVATAR_SIM_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config")
  add_test(NAME test_sim_node COMMAND test_sim_node
           --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/test_sim_node.gtest.xml)
  set_tests_properties(test_sim_node PROPERTIES TIMEOUT 150)
  add_executable(test_tools test/test_tools.cpp tools/png_writer.cpp)
  target_link_libraries(test_tools PRIVATE qavatar_msgs::base qavatar_msgs::testing GTest::gtest_main)
  target_link_libraries(test_tools PRIVATE qavatar_core::env PNG::PNG)  # the PNG writer and its round trip
  target_compile_options(test_tools PRIVATE ${QAVATAR_WARNINGS})
  target_compile_definitions(test_tools PRIVATE
    QAVATAR_SIM_ENVS="$<TARGET_FILE:qavatar_sim_envs>"
    QAVATAR_SIM_RENDER="$<TARGET_FILE:qavatar_sim_render>")
  add_test(NAME test_tools COMMAND test_tools
           --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/test_tools.gtest.xml)
  # The tools read the models from the source tree, so the tests do not need an install.
  set_tests_properties(test_tools PROPERTIES TIMEOUT 120
    ENVIRONMENT "QAVATAR_SIM_MODELS=${CMAKE_CURRENT_SOURCE_DIR}/models")
endif()
