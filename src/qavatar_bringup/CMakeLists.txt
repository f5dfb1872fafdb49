cmake_minimum_required(VERSION 3.16)
project(qavatar_bringup VERSION 0.1.0 LANGUAGES CXX)

find_package(qavatar_msgs REQUIRED)

install(PROGRAMS scripts/qavatar DESTINATION bin)
install(FILES package.xml DESTINATION share/qavatar_bringup)

include(CTest)
if(BUILD_TESTING)
  # The command line itself: dispatch, listing, unknown names -> exit 2.
  add_test(NAME test_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/test_cli.sh
           ${CMAKE_CURRENT_SOURCE_DIR}/scripts/qavatar)
endif()
