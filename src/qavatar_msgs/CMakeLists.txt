cmake_minimum_required(VERSION 3.16)
project(qavatar_msgs VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(QAVATAR_WARNINGS "-Wall;-Wextra;-Wpedantic" CACHE STRING "warning flags for our own code")

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED)  # DDS-Security keystores and their checks (security/)
find_package(tinyxml2 REQUIRED)   # sros2 policies and DDS-Security permissions documents
find_program(FASTDDSGEN fastddsgen REQUIRED)

# --- message types: generated from msg/*.idl at build time, never committed --------------
set(QAVATAR_MSG_TYPES Time RobotState Observation Action Transition EpisodeSummary
    PolicyWeights TrainingStatus EnvSpec LearnerFeedback)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/qavatar_msgs/msg)
set(idl_files)
set(gen_sources)
set(gen_headers)
set(includes "")
set(traits "")
# Layout hash of a type: SHA-256 of its IDL and of the IDL files it includes, comments and
# whitespace removed (a comment edit keeps the hash, any change of layout changes it).
function(qavatar_idl_text file out)
  file(READ ${file} text)
  string(REGEX REPLACE "//[^\n]*" "" text "${text}")
  string(REGEX REPLACE "[ \t\r\n]+" "" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()
foreach(type ${QAVATAR_MSG_TYPES})
  qavatar_idl_text(${CMAKE_CURRENT_SOURCE_DIR}/msg/${type}.idl layout)
  string(REGEX MATCHALL "#include\"[A-Za-z0-9_]+\\.idl\"" incs "${layout}")
  foreach(inc ${incs})
    string(REGEX REPLACE "#include\"([A-Za-z0-9_]+\\.idl)\"" "\\1" inc_file "${inc}")
    qavatar_idl_text(${CMAKE_CURRENT_SOURCE_DIR}/msg/${inc_file} inc_layout)
    string(APPEND layout "${inc_layout}")
  endforeach()
  string(SHA256 hash "${layout}")
  string(SUBSTRING "${hash}" 0 32 hash)
  list(APPEND idl_files ${CMAKE_CURRENT_SOURCE_DIR}/msg/${type}.idl)
  list(APPEND gen_sources ${gen_dir}/${type}.cxx ${gen_dir}/${type}PubSubTypes.cxx)
  list(APPEND gen_headers ${gen_dir}/${type}.h ${gen_dir}/${type}PubSubTypes.h)
  string(APPEND includes "#include \"qavatar_msgs/msg/${type}PubSubTypes.h\"\n")
  string(APPEND traits "template <>\nstruct TypeSupportOf<msg::${type}> {\n"
         "  using PubSubType = msg::${type}PubSubType;\n"
         "  static constexpr const char* kName = \"qavatar_msgs::msg::dds_::${type}_\";\n"
         "  static constexpr const char* kTypeHash = \"${hash}\";\n"
         "  static constexpr bool kForeign = false;\n};\n")
endforeach()
# ROS 2 types (msg/ros2/<package>.idl, one file per ROS 2 package), so that ROS 2 drivers can talk
# to our nodes (docs/real_arm.md). Foreign: ROS 2 writers announce no qavatar type hash, so a
# reader of these types also takes writers that announce none (kForeign); a writer announcing
# another hash is still refused. Our own endpoints announce the hash as usual.
set(QAVATAR_ROS2_MSG_FILES builtin_interfaces std_msgs sensor_msgs)  # includes before includers
set(QAVATAR_ROS2_MSG_TYPES builtin_interfaces/Time std_msgs/Header std_msgs/MultiArrayDimension
    std_msgs/MultiArrayLayout std_msgs/Float64MultiArray sensor_msgs/JointState)
set(ros2_idl_files)
set(ros2_gen_sources)
set(ros2_gen_headers)
foreach(file ${QAVATAR_ROS2_MSG_FILES})
  qavatar_idl_text(${CMAKE_CURRENT_SOURCE_DIR}/msg/ros2/${file}.idl text)
  string(REGEX MATCHALL "#include\"[A-Za-z0-9_]+\\.idl\"" incs "${text}")
  foreach(inc ${incs})  # the included files' layouts are known already (listed before)
    string(REGEX REPLACE "#include\"([A-Za-z0-9_]+)\\.idl\"" "\\1" inc_name "${inc}")
    string(APPEND text "${ros2_layout_${inc_name}}")
  endforeach()
  set(ros2_layout_${file} "${text}")
  list(APPEND ros2_idl_files ${CMAKE_CURRENT_SOURCE_DIR}/msg/ros2/${file}.idl)
  list(APPEND ros2_gen_sources ${gen_dir}/${file}.cxx ${gen_dir}/${file}PubSubTypes.cxx)
  list(APPEND ros2_gen_headers ${gen_dir}/${file}.h ${gen_dir}/${file}PubSubTypes.h)
  string(APPEND includes "#include \"qavatar_msgs/msg/${file}PubSubTypes.h\"\n")
endforeach()
foreach(entry ${QAVATAR_ROS2_MSG_TYPES})
  string(REPLACE "/" ";" parts "${entry}")
  list(GET parts 0 package)
  list(GET parts 1 type)
  string(SHA256 hash "${ros2_layout_${package}}")
  string(SUBSTRING "${hash}" 0 32 hash)
  string(APPEND traits "template <>\nstruct TypeSupportOf<::${package}::msg::${type}> {\n"
         "  using PubSubType = ::${package}::msg::${type}PubSubType;\n"
         "  static constexpr const char* kName = \"${package}::msg::dds_::${type}_\";\n"
         "  static constexpr const char* kTypeHash = \"${hash}\";\n"
         "  static constexpr bool kForeign = true;\n};\n")
endforeach()
add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -typeros2 -replace -I ${CMAKE_CURRENT_SOURCE_DIR}/msg -d ${gen_dir} ${idl_files}
  DEPENDS ${idl_files}
  COMMENT "fastddsgen: generating type support for ${QAVATAR_MSG_TYPES}"
  VERBATIM)
add_custom_command(
  OUTPUT ${ros2_gen_sources} ${ros2_gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -typeros2 -replace -I ${CMAKE_CURRENT_SOURCE_DIR}/msg/ros2 -d ${gen_dir} ${ros2_idl_files}
  DEPENDS ${ros2_idl_files}
  COMMENT "fastddsgen: generating type support for the ROS 2 types ${QAVATAR_ROS2_MSG_TYPES}"
  VERBATIM)
list(APPEND gen_sources ${ros2_gen_sources})
list(APPEND gen_headers ${ros2_gen_headers})
set(QAVATAR_MSGS_INCLUDES "${includes}")
set(QAVATAR_MSGS_TRAITS "${traits}")
configure_file(cmake/type_support.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/qavatar_msgs/type_support.hpp @ONLY)

# Generated code is not ours: compile it without our warning flags.
add_library(qavatar_msgs_types ${gen_sources})
target_include_directories(qavatar_msgs_types SYSTEM PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<BUILD_INTERFACE:${gen_dir}>
  $<INSTALL_INTERFACE:include/qavatar_msgs/generated>
  $<INSTALL_INTERFACE:include/qavatar_msgs/generated/qavatar_msgs/msg>)
target_link_libraries(qavatar_msgs_types PUBLIC fastcdr fastrtps)
set_target_properties(qavatar_msgs_types PROPERTIES EXPORT_NAME types)

# --- base: what every executable shares, without DDS (errors and exit codes, logging,
# parameters, signals). Libraries that must not know DDS (qavatar_core, qavatar_sim) use it.
add_library(qavatar_msgs_base
  src/call_watchdog.cpp
  src/errors.cpp
  src/logging.cpp
  src/parameters.cpp
  src/security/process_enclave.cpp
  src/shutdown.cpp)
target_include_directories(qavatar_msgs_base PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(qavatar_msgs_base PUBLIC yaml-cpp Threads::Threads)
target_compile_options(qavatar_msgs_base PRIVATE ${QAVATAR_WARNINGS})
set_target_properties(qavatar_msgs_base PROPERTIES EXPORT_NAME base)

# --- security: sros2-layout keystores, policies, and the checks of a node's enclave (OpenSSL) -
add_library(qavatar_msgs_security
  src/security/enclave.cpp
  src/security/files.cpp
  src/security/keystore.cpp
  src/security/openssl.cpp
  src/security/policy.cpp)
target_link_libraries(qavatar_msgs_security PUBLIC qavatar_msgs_base PRIVATE OpenSSL::Crypto tinyxml2::tinyxml2)
target_compile_options(qavatar_msgs_security PRIVATE ${QAVATAR_WARNINGS})
set_target_properties(qavatar_msgs_security PROPERTIES EXPORT_NAME security)
add_library(qavatar_msgs::security ALIAS qavatar_msgs_security)

# --- node runtime: participant, typed pub/sub, QoS, topic names ----------------------------
add_library(qavatar_msgs_runtime
  src/discovery.cpp
  src/node.cpp
  src/qos.cpp
  src/server_watch.cpp
  src/wire.cpp)
target_link_libraries(qavatar_msgs_runtime PUBLIC qavatar_msgs_base qavatar_msgs_types
                      PRIVATE qavatar_msgs_security)
target_compile_options(qavatar_msgs_runtime PRIVATE ${QAVATAR_WARNINGS})
# The QoS profiles every node loads (dds/qavatar_qos.xml; config/dds/ links to it).
target_compile_definitions(qavatar_msgs_runtime PRIVATE
  QAVATAR_MSGS_QOS_PROFILES="${CMAKE_INSTALL_PREFIX}/share/qavatar_msgs/dds/qavatar_qos.xml")
set_target_properties(qavatar_msgs_runtime PROPERTIES EXPORT_NAME runtime)
# --- introspection: message printers and the type table behind `qavatar topic` / `node` ------
add_library(qavatar_msgs_introspection
  src/introspection/field_writer.cpp
  src/introspection/graph.cpp
  src/introspection/message_types.cpp
  src/introspection/rate_window.cpp)
target_link_libraries(qavatar_msgs_introspection PUBLIC qavatar_msgs_runtime)
target_compile_options(qavatar_msgs_introspection PRIVATE ${QAVATAR_WARNINGS})
set_target_properties(qavatar_msgs_introspection PROPERTIES EXPORT_NAME introspection)
add_library(qavatar_msgs::introspection ALIAS qavatar_msgs_introspection)
add_library(qavatar_msgs::base ALIAS qavatar_msgs_base)
add_library(qavatar_msgs::types ALIAS qavatar_msgs_types)
add_library(qavatar_msgs::runtime ALIAS qavatar_msgs_runtime)

# --- verbs: `qavatar topic`, `qavatar node` (found by the dispatcher in lib/qavatar/verbs) ---
foreach(verb topic node security)
  add_executable(qavatar_msgs_verb_${verb} verbs/${verb}.cpp)
  target_link_libraries(qavatar_msgs_verb_${verb} PRIVATE qavatar_msgs_introspection)
  target_compile_options(qavatar_msgs_verb_${verb} PRIVATE ${QAVATAR_WARNINGS})
  set_target_properties(qavatar_msgs_verb_${verb} PROPERTIES OUTPUT_NAME ${verb}
                        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/verbs)
  install(TARGETS qavatar_msgs_verb_${verb} DESTINATION lib/qavatar/verbs)
endforeach()
target_link_libraries(qavatar_msgs_verb_security PRIVATE qavatar_msgs_security)

# --- benchmark ------------------------------------------------------------------------------
add_executable(bench_dds_roundtrip bench/dds_roundtrip.cpp)
find_package(nlohmann_json 3 REQUIRED)  # the figures' JSON lines
target_link_libraries(bench_dds_roundtrip PRIVATE qavatar_msgs_runtime nlohmann_json::nlohmann_json)
target_compile_options(bench_dds_roundtrip PRIVATE ${QAVATAR_WARNINGS})

# --- fuzz targets (scripts/fuzz): libFuzzer, clang only, in a build directory of their own ----
option(QAVATAR_FUZZ "build the libFuzzer targets (needs clang; see scripts/fuzz)" OFF)
if(QAVATAR_FUZZ)
  foreach(f fuzz_decode fuzz_parameters)
    add_executable(${f} fuzz/${f}.cpp)
    target_link_libraries(${f} PRIVATE qavatar_msgs_base qavatar_msgs_types)
    target_link_options(${f} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# --- testing: the child-process helper of every package's multi-process tests (header-only).
# Not in the public include tree: installed under share/ for the other packages' tests.
add_library(qavatar_msgs_testing INTERFACE)
target_include_directories(qavatar_msgs_testing INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/testing>
  $<INSTALL_INTERFACE:share/qavatar_msgs/testing>)
set_target_properties(qavatar_msgs_testing PROPERTIES EXPORT_NAME testing)
add_library(qavatar_msgs::testing ALIAS qavatar_msgs_testing)

# --- install and export -------------------------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION include)
install(FILES ${gen_headers} DESTINATION include/qavatar_msgs/generated/qavatar_msgs/msg)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/qavatar_msgs/type_support.hpp
        DESTINATION include/qavatar_msgs/generated/qavatar_msgs)
install(DIRECTORY msg/ DESTINATION share/qavatar_msgs/msg)
install(FILES dds/qavatar_qos.xml DESTINATION share/qavatar_msgs/dds)
# Two export sets, one per component (see cmake/qavatar_msgsConfig.cmake.in): a project that
# asks for `base` never looks for Fast DDS.
install(TARGETS qavatar_msgs_base qavatar_msgs_testing EXPORT qavatar_msgs_baseTargets
        LIBRARY DESTINATION lib ARCHIVE DESTINATION lib RUNTIME DESTINATION bin)
install(DIRECTORY testing/ DESTINATION share/qavatar_msgs/testing)
install(TARGETS qavatar_msgs_types qavatar_msgs_security qavatar_msgs_runtime qavatar_msgs_introspection
        EXPORT qavatar_msgs_runtimeTargets
        LIBRARY DESTINATION lib ARCHIVE DESTINATION lib RUNTIME DESTINATION bin)
install(TARGETS bench_dds_roundtrip DESTINATION lib/qavatar/bench)
install(EXPORT qavatar_msgs_baseTargets NAMESPACE qavatar_msgs:: DESTINATION share/qavatar_msgs/cmake)
install(EXPORT qavatar_msgs_runtimeTargets NAMESPACE qavatar_msgs:: DESTINATION share/qavatar_msgs/cmake)
configure_package_config_file(cmake/qavatar_msgsConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/qavatar_msgsConfig.cmake INSTALL_DESTINATION share/qavatar_msgs/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/qavatar_msgsConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/qavatar_msgsConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/qavatar_msgsConfigVersion.cmake
        DESTINATION share/qavatar_msgs/cmake)
install(FILES package.xml DESTINATION share/qavatar_msgs)

# --- tests --------------------------------------------------------------------------------
include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_executable(msgs_test_peer test/peer.cpp)
  target_link_libraries(msgs_test_peer PRIVATE qavatar_msgs_runtime)
  target_compile_options(msgs_test_peer PRIVATE ${QAVATAR_WARNINGS})
  foreach(t test_serialization test_ros2_types test_parameters test_config_table test_pubsub test_multiprocess test_qos
            test_logging test_call_watchdog test_discovery)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE qavatar_msgs_runtime qavatar_msgs_testing GTest::gtest_main)
    target_compile_options(${t} PRIVATE ${QAVATAR_WARNINGS})
    target_compile_definitions(${t} PRIVATE
      QAVATAR_TEST_PEER="$<TARGET_FILE:msgs_test_peer>"
      QAVATAR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
    add_test(NAME ${t} COMMAND ${t} --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/${t}.gtest.xml)
    set_tests_properties(${t} PROPERTIES TIMEOUT 120)
  endforeach()
  add_executable(test_security test/test_security.cpp)
  target_link_libraries(test_security PRIVATE qavatar_msgs_runtime qavatar_msgs_security
                        qavatar_msgs_testing GTest::gtest_main)
  target_compile_options(test_security PRIVATE ${QAVATAR_WARNINGS})
  target_compile_definitions(test_security PRIVATE
    QAVATAR_SHIPPED_POLICY="${CMAKE_CURRENT_SOURCE_DIR}/../../config/security/policy_ur5e.xml"
    QAVATAR_SHIPPED_LAUNCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config/launch")
  add_test(NAME test_security COMMAND test_security
           --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/test_security.gtest.xml)
  set_tests_properties(test_security PROPERTIES TIMEOUT 120)
  add_executable(test_topics test/test_topics.cpp)
  target_link_libraries(test_topics PRIVATE qavatar_msgs_runtime GTest::gtest_main)
  target_compile_options(test_topics PRIVATE ${QAVATAR_WARNINGS})
  target_compile_definitions(test_topics PRIVATE
    QAVATAR_DOCS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../docs")
  add_test(NAME test_topics COMMAND test_topics --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/test_topics.gtest.xml)
  set_tests_properties(test_topics PROPERTIES TIMEOUT 60)
  # A user's profiles file named by FASTRTPS_DEFAULT_PROFILES_FILE (its own process: Fast DDS
  # reads the variable once).
  add_executable(test_qos_override test/test_qos_override.cpp)
  target_link_libraries(test_qos_override PRIVATE qavatar_msgs_runtime qavatar_msgs_testing
                        GTest::gtest_main)
  target_compile_options(test_qos_override PRIVATE ${QAVATAR_WARNINGS})
  add_test(NAME test_qos_override COMMAND test_qos_override
           --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/test_qos_override.gtest.xml)
  set_tests_properties(test_qos_override PROPERTIES TIMEOUT 60 ENVIRONMENT
    "FASTRTPS_DEFAULT_PROFILES_FILE=${CMAKE_CURRENT_SOURCE_DIR}/test/data/override_qos.xml")
  # The introspection library and the `topic` / `node` verbs as separate processes.
  add_executable(test_introspection test/test_introspection.cpp)
  target_link_libraries(test_introspection PRIVATE qavatar_msgs_introspection qavatar_msgs_testing
                        GTest::gtest_main)
  target_compile_options(test_introspection PRIVATE ${QAVATAR_WARNINGS})
  target_compile_definitions(test_introspection PRIVATE
    QAVATAR_TOPIC_VERB="$<TARGET_FILE:qavatar_msgs_verb_topic>"
    QAVATAR_NODE_VERB="$<TARGET_FILE:qavatar_msgs_verb_node>"
    QAVATAR_MSG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/msg")
  add_test(NAME test_introspection COMMAND test_introspection --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/test_introspection.gtest.xml)
  set_tests_properties(test_introspection PROPERTIES TIMEOUT 300)
endif()
