cmake_minimum_required(VERSION 3.10)
project(hexa_bringup)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib hexa_msgs geometry_msgs
  rosbag rosbag_storage topic_tools nav_msgs rosgraph_msgs)

catkin_package(
  CATKIN_DEPENDS roscpp nodelet hexa_msgs geometry_msgs
)

# --- Recorder and benchmark nodelets (helper "record"; nodelet_plugins.xml) ---------------------
add_library(hexa_bringup_nodelets
  src/nodelets/recorder_nodelet.cpp
  src/nodelets/bench_nodelets.cpp)
target_include_directories(hexa_bringup_nodelets PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(hexa_bringup_nodelets ${catkin_LIBRARIES})
add_dependencies(hexa_bringup_nodelets ${catkin_EXPORTED_TARGETS})
install(TARGETS hexa_bringup_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# --- Python tools (run with /usr/bin/python3; helper modules sit next to the scripts) -------------
catkin_install_python(PROGRAMS
  scripts/scenario_player
  scripts/status
  scripts/analyze
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES
  scripts/scenario_player_core.py
  scripts/status_core.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY launch config scenarios DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)

  # Offline Python unit test (no ROS master): rosunit writes a JUnit file into test_results.
  function(hexa_add_pyunit file)
    get_filename_component(_name ${file} NAME_WE)
    set(_xml "pyunit-${_name}.xml")
    catkin_run_tests_target("pyunit" ${_name} "${_xml}"
      COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${file} --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/${_xml}"
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endfunction()

  hexa_add_pyunit(test/test_scenario_player.py)
  hexa_add_pyunit(test/test_status.py)
  # Recording, analysis, replay (helper "record").
  hexa_add_pyunit(test/test_analyze.py)
  add_rostest(test/test_record_bench.test)
endif()
