cmake_minimum_required(VERSION 3.16)
project(qavatar_bringup VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(QAVATAR_WARNINGS "-Wall;-Wextra;-Wpedantic" CACHE STRING "warning flags for our own code")

find_package(qavatar_msgs REQUIRED)
find_package(qavatar_core REQUIRED)
find_package(qavatar_sim REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # every JSON the verbs write
find_package(CLI11 2 REQUIRED)  # the verbs' flags

# --- verbs: `qavatar train`, `qavatar eval` (in-process; no DDS) ---------------------------
add_library(qavatar_verb_support STATIC verbs/verb_support.cpp verbs/training_verb.cpp)
target_link_libraries(qavatar_verb_support PUBLIC qavatar_core::core qavatar_sim::sim qavatar_msgs::base
                      nlohmann_json::nlohmann_json PRIVATE CLI11::CLI11)
target_compile_options(qavatar_verb_support PRIVATE ${QAVATAR_WARNINGS})
foreach(verb train eval transfer fit_flow)
  add_executable(qavatar_verb_${verb} verbs/${verb}.cpp)
  target_link_libraries(qavatar_verb_${verb} PRIVATE qavatar_verb_support qavatar_sim::sim)
  target_compile_options(qavatar_verb_${verb} PRIVATE ${QAVATAR_WARNINGS})
  string(REPLACE "_" "-" verb_name ${verb})  # fit_flow -> `qavatar fit-flow`
  set_target_properties(qavatar_verb_${verb} PROPERTIES OUTPUT_NAME ${verb_name})
  install(TARGETS qavatar_verb_${verb} DESTINATION lib/qavatar/verbs)
endforeach()

add_executable(qavatar_verb_export_policy verbs/export_policy.cpp)
target_link_libraries(qavatar_verb_export_policy PRIVATE qavatar_verb_support)
target_compile_options(qavatar_verb_export_policy PRIVATE ${QAVATAR_WARNINGS})
set_target_properties(qavatar_verb_export_policy PROPERTIES OUTPUT_NAME export-policy)
install(TARGETS qavatar_verb_export_policy DESTINATION lib/qavatar/verbs)

# `qavatar tabular`: the finite-MDP prototype (Eigen; only the flag parsing comes from the
# verb support library).
add_executable(qavatar_verb_tabular verbs/tabular.cpp)
target_link_libraries(qavatar_verb_tabular PRIVATE qavatar_verb_support qavatar_core::tabular)
target_compile_options(qavatar_verb_tabular PRIVATE ${QAVATAR_WARNINGS})
set_target_properties(qavatar_verb_tabular PROPERTIES OUTPUT_NAME tabular)
install(TARGETS qavatar_verb_tabular DESTINATION lib/qavatar/verbs)

# --- `qavatar launch`: yaml-cpp and msgs' base only (no LibTorch, no DDS), so the launcher
# starts in milliseconds and runs wherever the nodes run.
add_library(qavatar_launch STATIC launch/launch_file.cpp launch/process_group.cpp)
target_include_directories(qavatar_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qavatar_launch PUBLIC qavatar_msgs::base)
target_compile_options(qavatar_launch PRIVATE ${QAVATAR_WARNINGS})
add_executable(qavatar_verb_launch verbs/launch.cpp)
target_link_libraries(qavatar_verb_launch PRIVATE qavatar_launch)
target_compile_options(qavatar_verb_launch PRIVATE ${QAVATAR_WARNINGS})
set_target_properties(qavatar_verb_launch PROPERTIES OUTPUT_NAME launch)
install(TARGETS qavatar_verb_launch DESTINATION lib/qavatar/verbs)

# `qavatar experiment`: the grid runner (yaml-cpp and msgs' base only).
add_executable(qavatar_verb_experiment verbs/experiment.cpp)
target_link_libraries(qavatar_verb_experiment PRIVATE qavatar_msgs::base CLI11::CLI11)
target_compile_options(qavatar_verb_experiment PRIVATE ${QAVATAR_WARNINGS})
set_target_properties(qavatar_verb_experiment PROPERTIES OUTPUT_NAME experiment)
install(TARGETS qavatar_verb_experiment DESTINATION lib/qavatar/verbs)

# --- `qavatar report`: statistics, SVG charts and the HTML/CSV/JSON writers; yaml-cpp and
# msgs' base only, like the launcher (it reads run directories, it trains nothing).
add_library(qavatar_report STATIC report/stats.cpp report/run_data.cpp report/svg_plot.cpp
            report/analysis.cpp report/html_page.cpp report/exports.cpp report/scaling.cpp)
target_include_directories(qavatar_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qavatar_report PUBLIC qavatar_msgs::base nlohmann_json::nlohmann_json)
target_compile_options(qavatar_report PRIVATE ${QAVATAR_WARNINGS})
add_executable(qavatar_verb_report verbs/report.cpp)
target_link_libraries(qavatar_verb_report PRIVATE qavatar_report CLI11::CLI11)
target_compile_options(qavatar_verb_report PRIVATE ${QAVATAR_WARNINGS})
set_target_properties(qavatar_verb_report PROPERTIES OUTPUT_NAME report)
install(TARGETS qavatar_verb_report DESTINATION lib/qavatar/verbs)

install(PROGRAMS scripts/qavatar DESTINATION bin)
install(PROGRAMS bench/graph.sh DESTINATION lib/qavatar/bench RENAME bench_graph)
install(PROGRAMS bench/threads.sh DESTINATION lib/qavatar/bench RENAME bench_threads)
install(PROGRAMS bench/scaling.sh DESTINATION lib/qavatar/bench RENAME bench_scaling)
install(PROGRAMS bench/discovery_server.sh DESTINATION lib/qavatar/bench RENAME bench_discovery_server)
install(FILES bench/netns.sh DESTINATION lib/qavatar/bench)
install(DIRECTORY sources/ DESTINATION share/qavatar_bringup/sources PATTERN "*.fitstate" EXCLUDE)
install(FILES package.xml DESTINATION share/qavatar_bringup)

include(CTest)
if(BUILD_TESTING)
  # The command line itself: dispatch, listing, unknown names -> exit 2.
  add_test(NAME test_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/test_cli.sh
           ${CMAKE_CURRENT_SOURCE_DIR}/scripts/qavatar)
  # The train and eval verbs end to end on a short run.
  add_test(NAME test_train_eval COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/test_train_eval.sh
           $<TARGET_FILE:qavatar_verb_train> $<TARGET_FILE:qavatar_verb_eval>
           ${CMAKE_CURRENT_SOURCE_DIR}/../../config)
  set_tests_properties(test_train_eval PROPERTIES TIMEOUT 600)
  # `qavatar fit-flow` and `qavatar transfer` end to end on a tiny Door source the test trains
  # (a source of the current task version; the shipped ones may be of an older one).
  add_test(NAME test_transfer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/test_transfer.sh
           $<TARGET_FILE:qavatar_verb_fit_flow> $<TARGET_FILE:qavatar_verb_transfer>
           ${CMAKE_CURRENT_SOURCE_DIR}/../../config $<TARGET_FILE:qavatar_verb_train>)
  set_tests_properties(test_transfer PROPERTIES TIMEOUT 600)
  # The grid runner: its children are `qavatar transfer` from the installed command line.
  add_test(NAME test_experiment COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/test_experiment.sh
           $<TARGET_FILE:qavatar_verb_experiment> ${CMAKE_CURRENT_SOURCE_DIR}/../..)
  set_tests_properties(test_experiment PROPERTIES TIMEOUT 600)
  # `qavatar tabular`: exit codes, the toy's figures, --json parses.
  add_test(NAME test_tabular_verb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/test_tabular_verb.sh
           $<TARGET_FILE:qavatar_verb_tabular>)
  # The launch file parser and substitutions, and the output line splitting (the processes
  # themselves: qavatar_system_tests' test_launcher).
  find_package(GTest REQUIRED)
  foreach(t test_launch_file test_line_splitter)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE qavatar_launch GTest::gtest_main)
    target_compile_options(${t} PRIVATE ${QAVATAR_WARNINGS})
    add_test(NAME ${t} COMMAND ${t}
             --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/${t}.gtest.xml)
    set_tests_properties(${t} PROPERTIES TIMEOUT 30)
  endforeach()
  # `qavatar report`: its statistics against hand-computed values, and the page as headless
  # Chromium draws it (skipped without chromium unless CI is set).
  find_package(PNG REQUIRED)
  foreach(t test_report_stats test_report_render test_report_scaling)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE qavatar_report qavatar_msgs::testing GTest::gtest_main)
    target_compile_options(${t} PRIVATE ${QAVATAR_WARNINGS})
    add_test(NAME ${t} COMMAND ${t}
             --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${PROJECT_NAME}/${t}.gtest.xml)
  endforeach()
  target_link_libraries(test_report_render PRIVATE PNG::PNG)
  set_tests_properties(test_report_stats test_report_scaling PROPERTIES TIMEOUT 30)
  set_tests_properties(test_report_render PROPERTIES TIMEOUT 90)
  # The verb on the committed runs of docs/results: files written, exit codes.
  add_test(NAME test_report_verb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/test_report_verb.sh
           $<TARGET_FILE:qavatar_verb_report> ${CMAKE_CURRENT_SOURCE_DIR}/../../docs/results)
  set_tests_properties(test_report_verb PROPERTIES TIMEOUT 60)
  # The launcher must stay light: neither LibTorch nor Fast DDS among its linked libraries
  # (yaml-cpp must be listed, so an empty or failed readelf cannot pass).
  add_test(NAME test_launch_links_light
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/test_launch_links_light.sh
                   $<TARGET_FILE:qavatar_verb_launch>)
endif()
