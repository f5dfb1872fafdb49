cmake_minimum_required(VERSION 3.16)
project(qavatar_system_tests LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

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

  # Hostile peers: a test-only client on plain Fast DDS (hostile/hostile_client.hpp) against
  # our runtime's subscriptions and against sim_node as a separate process.
  find_package(qavatar_msgs REQUIRED COMPONENTS runtime)
  find_package(GTest REQUIRED)
  # colcon passes the workspace's prefixes in the environment, a plain cmake call as a variable.
  string(REPLACE ":" ";" env_prefixes "$ENV{CMAKE_PREFIX_PATH}")
  set(sim_hints)
  foreach(prefix ${CMAKE_PREFIX_PATH} ${env_prefixes})
    list(APPEND sim_hints ${prefix}/lib/qavatar_sim)
  endforeach()
  find_program(QAVATAR_SIM_NODE sim_node HINTS ${sim_hints} NO_DEFAULT_PATH REQUIRED)
  add_library(hostile_client STATIC hostile/hostile_client.cpp)
  target_link_libraries(hostile_client PUBLIC qavatar_msgs::runtime qavatar_msgs::testing)
  target_compile_options(hostile_client PRIVATE -Wall -Wextra -Wpedantic)
  foreach(t test_hostile_runtime test_hostile_sim_node)
    add_executable(${t} hostile/${t}.cpp)
    target_link_libraries(${t} PRIVATE hostile_client GTest::gtest_main)
    target_compile_options(${t} PRIVATE -Wall -Wextra -Wpedantic)
    target_compile_definitions(${t} PRIVATE QAVATAR_SIM_NODE="${QAVATAR_SIM_NODE}")
    add_test(NAME ${t} COMMAND ${t} --gtest_output=xml:${results}/${t}.gtest.xml)
  endforeach()
  # The real-arm driver contract (docs/real_arm.md): mock_arm_node and sim_node against
  # `qavatar driver-check`, each as a separate process.
  find_program(QAVATAR_MOCK_ARM_NODE mock_arm_node HINTS ${sim_hints} NO_DEFAULT_PATH REQUIRED)
  set(verb_hints)
  foreach(prefix ${CMAKE_PREFIX_PATH} ${env_prefixes})
    list(APPEND verb_hints ${prefix}/lib/qavatar/verbs)
  endforeach()
  find_program(QAVATAR_DRIVER_CHECK driver-check HINTS ${verb_hints} NO_DEFAULT_PATH REQUIRED)
  add_executable(test_driver_contract driver/test_driver_contract.cpp)
  target_link_libraries(test_driver_contract PRIVATE hostile_client GTest::gtest_main)
  target_compile_options(test_driver_contract PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(test_driver_contract PRIVATE
    QAVATAR_SIM_NODE="${QAVATAR_SIM_NODE}"
    QAVATAR_MOCK_ARM_NODE="${QAVATAR_MOCK_ARM_NODE}"
    QAVATAR_DRIVER_CHECK="${QAVATAR_DRIVER_CHECK}")
  # One ctest per case (each well under 60 s), so that `ctest -R` can pick one.
  foreach(case MockArmQavatarInterfacePassesDriverCheck MockArmRos2ControlInterfacePassesDriverCheck
          MockArmRos2ControlUnderANamespacePassesDriverCheck
          SimNodeWithRobosuitesSoftArmFailsOnlyResponseRows
          SimNodeWithTheTrackingArmControllerPassesDriverCheck
          DriverCheckFailsADriverThatMissesTheRate DriverCheckUsageErrorsExit2
          Ros2WritersWithoutOurHashDriveTheMockAndOtherLayoutsAreRefused MockArmNodeLinksNoMujoco)
    add_test(NAME test_driver_contract.${case} COMMAND test_driver_contract
             --gtest_filter=DriverContract.${case}
             --gtest_output=xml:${results}/test_driver_contract.${case}.gtest.xml)
    set_tests_properties(test_driver_contract.${case} PROPERTIES TIMEOUT 60 RESOURCE_LOCK arm_rate)
  endforeach()
  set_tests_properties(test_hostile_runtime PROPERTIES TIMEOUT 120)

  # The node graph: sim_node, policy_node and learner_node as separate processes.
  set(core_hints)
  foreach(prefix ${CMAKE_PREFIX_PATH} ${env_prefixes})
    list(APPEND core_hints ${prefix}/lib/qavatar_core)
  endforeach()
  find_program(QAVATAR_POLICY_NODE policy_node HINTS ${core_hints} NO_DEFAULT_PATH REQUIRED)
  find_program(QAVATAR_LEARNER_NODE learner_node HINTS ${core_hints} NO_DEFAULT_PATH REQUIRED)
  # The graph's tests (graph/) and the forging and faulty participants against a running graph
  # (hostile/, on the graph harness). RESOURCE_LOCKs bound the load the load-sensitive tests
  # see under `ctest -j`: the five programs that run a training graph (0.3-0.6 of a core each,
  # measured: CPU time over wall) hold `graph_a` or `graph_b`, so at most two of them run at
  # once (the two groups balanced by length); the driver checks, which time a driver's rate and
  # hold but use under 0.1 of a core (0.2-0.9 s of CPU in 11-13 s), hold `arm_rate`: one at a
  # time, beside them.
  foreach(t graph/test_graph hostile/test_hostile_learner)
    get_filename_component(name ${t} NAME)
    add_executable(${name} ${t}.cpp)
    target_link_libraries(${name} PRIVATE qavatar_msgs::runtime qavatar_msgs::testing GTest::gtest_main)
    target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
    target_compile_definitions(${name} PRIVATE QAVATAR_SIM_NODE="${QAVATAR_SIM_NODE}"
                               QAVATAR_POLICY_NODE="${QAVATAR_POLICY_NODE}"
                               QAVATAR_LEARNER_NODE="${QAVATAR_LEARNER_NODE}")
    add_test(NAME ${name} COMMAND ${name} --gtest_output=xml:${results}/${name}.gtest.xml)
  endforeach()
  set_tests_properties(test_graph PROPERTIES TIMEOUT 600 RESOURCE_LOCK graph_a)
  target_link_libraries(test_hostile_learner PRIVATE hostile_client)  # readers that never take
  # Four graph runs, one of which may wait out the DDS watchdog (30 s) and a respawn; under ASan
  # each runs several times slower.
  set_tests_properties(test_hostile_learner PROPERTIES TIMEOUT 900 RESOURCE_LOCK graph_a)
  set_tests_properties(test_hostile_sim_node PROPERTIES TIMEOUT 600 RESOURCE_LOCK graph_b)

  # sim_node's ros2_control arm face (docs/real_arm.md): driver-check, the loop with
  # policy_node commanding through it, and a ROS 2-style writer without our type hash.
  add_executable(test_ros2_control driver/test_ros2_control.cpp)
  target_link_libraries(test_ros2_control PRIVATE hostile_client GTest::gtest_main)
  target_compile_options(test_ros2_control PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(test_ros2_control PRIVATE
    QAVATAR_SIM_NODE="${QAVATAR_SIM_NODE}"
    QAVATAR_POLICY_NODE="${QAVATAR_POLICY_NODE}"
    QAVATAR_DRIVER_CHECK="${QAVATAR_DRIVER_CHECK}")
  foreach(case SimNodeNeedsRealtime SimNodeWithRobosuitesSoftArmFailsOnlyResponseRowsAtTheUrLimit
          SimNodeWithTheTrackingArmControllerPassesDriverCheckAtItsLimit
          PolicyNodeDrivesSimNodeThroughForwardVelocityCommands
          Ros2WritersWithoutOurHashCommandSimNodeAndBadCommandsAreRejected
          AnExplicitNamespacePrefixesBothNodesRos2Topics)
    add_test(NAME test_ros2_control.${case} COMMAND test_ros2_control
             --gtest_filter=Ros2Control.${case}
             --gtest_output=xml:${results}/test_ros2_control.${case}.gtest.xml)
    set_tests_properties(test_ros2_control.${case} PROPERTIES TIMEOUT 90 RESOURCE_LOCK arm_rate)
  endforeach()

  # DDS-Security (docs/security.md): keystores made with `qavatar security`, the graph secured.
  find_package(qavatar_msgs REQUIRED COMPONENTS runtime)
  add_executable(test_security_graph security/test_security_graph.cpp)
  target_link_libraries(test_security_graph PRIVATE qavatar_msgs::runtime qavatar_msgs::security
                        qavatar_msgs::testing GTest::gtest_main)
  target_compile_options(test_security_graph PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(test_security_graph PRIVATE QAVATAR_SIM_NODE="${QAVATAR_SIM_NODE}"
    QAVATAR_POLICY_NODE="${QAVATAR_POLICY_NODE}" QAVATAR_LEARNER_NODE="${QAVATAR_LEARNER_NODE}"
    QAVATAR_SHIPPED_POLICY="${CMAKE_CURRENT_SOURCE_DIR}/../config/security/policy_ur5e.xml")
  add_test(NAME test_security_graph COMMAND test_security_graph
           --gtest_output=xml:${results}/test_security_graph.gtest.xml)
  # A graph run among them, and a capture of loopback that looks for its own observations'
  # floats: beside at most one other graph test (another domain), never a driver check.
  set_tests_properties(test_security_graph PROPERTIES TIMEOUT 600 RESOURCE_LOCK "graph_b;arm_rate")

  # The graph across hosts (network namespaces, a Fast DDS discovery server; root needed).
  add_executable(test_multihost multihost/test_multihost.cpp)
  target_link_libraries(test_multihost PRIVATE qavatar_msgs::runtime qavatar_msgs::testing
                        GTest::gtest_main)
  target_compile_options(test_multihost PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(test_multihost PRIVATE QAVATAR_SIM_NODE="${QAVATAR_SIM_NODE}"
    QAVATAR_POLICY_NODE="${QAVATAR_POLICY_NODE}" QAVATAR_LEARNER_NODE="${QAVATAR_LEARNER_NODE}")
  add_test(NAME test_multihost COMMAND test_multihost
           --gtest_output=xml:${results}/test_multihost.gtest.xml)
  set_tests_properties(test_multihost PROPERTIES TIMEOUT 600 RESOURCE_LOCK graph_b)

  # `qavatar launch` (qavatar_bringup) on real processes, through the installed command line: a
  # test-only node (never installed; the test puts it in a throw-away prefix) and sim_node.
  # qavatar_bringup installs no CMake config, so colcon puts only its bin/ on PATH.
  find_program(QAVATAR_CLI qavatar REQUIRED)
  target_compile_definitions(test_graph PRIVATE QAVATAR_CLI="${QAVATAR_CLI}")
  target_compile_definitions(test_hostile_learner PRIVATE QAVATAR_CLI="${QAVATAR_CLI}")
  target_compile_definitions(test_security_graph PRIVATE QAVATAR_CLI="${QAVATAR_CLI}")
  target_compile_definitions(test_multihost PRIVATE QAVATAR_CLI="${QAVATAR_CLI}")
  add_executable(launch_test_node launch/launch_test_node.cpp)
  target_compile_options(launch_test_node PRIVATE -Wall -Wextra -Wpedantic)
  add_executable(test_launcher launch/test_launcher.cpp)
  target_link_libraries(test_launcher PRIVATE qavatar_msgs::base qavatar_msgs::testing GTest::gtest_main)
  target_compile_options(test_launcher PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(test_launcher PRIVATE QAVATAR_CLI="${QAVATAR_CLI}"
                             LAUNCH_TEST_NODE="$<TARGET_FILE:launch_test_node>")
  add_test(NAME test_launcher COMMAND test_launcher --gtest_output=xml:${results}/test_launcher.gtest.xml)
  set_tests_properties(test_launcher PROPERTIES TIMEOUT 180 RESOURCE_LOCK arm_rate)
  # Longest first, on a fresh build too (ctest orders by COST until it has timings of its own):
  # seconds measured on the idle 2-core machine under `scripts/test`.
  set_tests_properties(test_graph PROPERTIES COST 100)
  set_tests_properties(test_hostile_learner PROPERTIES COST 90)
  set_tests_properties(test_multihost PROPERTIES COST 80)
  set_tests_properties(test_hostile_sim_node PROPERTIES COST 80)
  set_tests_properties(test_security_graph PROPERTIES COST 40)
endif()
