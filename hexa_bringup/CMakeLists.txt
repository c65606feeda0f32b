cmake_minimum_required(VERSION 3.10)
project(hexa_bringup)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Every warning is an error in our code; ROS, Boost and Eigen headers are included as SYSTEM.
add_compile_options(-Wall -Wextra -Werror)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS geometry_msgs hexa_msgs nav_msgs nodelet pluginlib rosbag
  rosbag_storage roscpp rosgraph_msgs std_msgs topic_tools)

# The tools' shared Python code: the hexa_bringup package in src/hexa_bringup (setup.py).
catkin_python_setup()

catkin_package(
  CATKIN_DEPENDS geometry_msgs hexa_msgs nav_msgs nodelet roscpp rosgraph_msgs std_msgs topic_tools
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

# --- Recorder and benchmark nodelets (helper "record"; nodelet_plugins.xml) ---------------------
# The bench plant publishes /clock as hexa_model/Plant does (its header-only ClockThrottle).
find_package(hexa_model REQUIRED)
add_library(${PROJECT_NAME}_nodelets
  src/nodelets/bench_plant.cpp
  src/nodelets/bench_relay.cpp
  src/nodelets/latency_probe.cpp
  src/nodelets/recorder_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelets SYSTEM PRIVATE ${hexa_model_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})
install(TARGETS ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# Library-only loop of the graph benchmark (scripts/benchmark_graph): hexa_sim's vehicle loop in
# one process, no ROS messages.
find_package(hexa_control REQUIRED)
find_package(hexa_allocation REQUIRED)
find_package(hexa_sim REQUIRED)
add_executable(benchmark_library_loop src/bench/benchmark_library_loop.cpp)
target_include_directories(benchmark_library_loop SYSTEM PRIVATE ${hexa_sim_INCLUDE_DIRS})
target_link_libraries(benchmark_library_loop ${hexa_sim_LIBRARIES})
install(TARGETS benchmark_library_loop RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# --- hexa_bringup._native: step metrics, circle and vehicle loop for the Python tools (pybind11) -
# Built next to the generated devel-space package so that `import hexa_bringup._native` works
# from devel and install alike.
# pybind11 follows catkin's FindPython (Python3, Interpreter only); its pybind11::module target
# needs the Development component too.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG REQUIRED)
# A plain MODULE library (catkin_lint understands it, unlike pybind11_add_module) with pybind11's
# usage requirements and the Python extension's file name; no LTO (its lto-wrapper warns).
add_library(${PROJECT_NAME}_native MODULE src/python/native.cpp src/python/vehicle_loop_py.cpp)
pybind11_extension(${PROJECT_NAME}_native)
set_target_properties(${PROJECT_NAME}_native PROPERTIES OUTPUT_NAME _native
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
target_include_directories(${PROJECT_NAME}_native SYSTEM PRIVATE ${hexa_sim_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_native PRIVATE pybind11::module ${hexa_sim_LIBRARIES})
install(TARGETS ${PROJECT_NAME}_native LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})

# --- Python tools (run with /usr/bin/python3; their code is in the hexa_bringup package) --------
catkin_install_python(PROGRAMS
  scripts/analyze
  scripts/benchmark_campaign
  scripts/benchmark_graph
  scripts/campaign
  scripts/compare_inner_loops
  scripts/replay
  scripts/scenario_player
  scripts/trajectory
  scripts/status
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The airframe files are hexa_description's (launch files find them by package).
install(DIRECTORY campaigns environments launch scenarios settings DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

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
  # Launch files (helper "bringup"): every file, and the argument combinations that switch
  # branches (modes, one process per stage, tools on, rotor-speed bypass).
  roslaunch_add_file_check(launch/sim.launch)
  roslaunch_add_file_check(launch/sim.launch mode:=rate)
  roslaunch_add_file_check(launch/sim.launch mode:=position one_manager:=false)
  roslaunch_add_file_check(launch/sim.launch controller:=pid motor_input:=rotor_speed record:=true rviz:=true)
  roslaunch_add_file_check(launch/vehicle.launch)
  roslaunch_add_file_check(launch/multi.launch)
  add_rostest(test/scenario_player_node.test)
  add_rostest(test/scenario_player_lockstep.test)
  add_rostest(test/sim_hover.test)
  add_rostest(test/sim_hover_processes.test)
  # Recording, analysis, replay (helper "record").
  hexa_add_pyunit(test/test_analyze.py)
  # The C++ metrics and circle through the binding = the former Python definitions.
  hexa_add_pyunit(test/test_metrics.py)
  hexa_add_pyunit(test/test_tracking.py)
  # Campaign runner (helper "campaign"): validation, expansion, a LocalCluster run, resume.
  hexa_add_pyunit(test/test_campaign.py)
  add_rostest(test/test_record_bench.test)
  add_rostest(test/test_replay_allocation.test)
  add_rostest(test/test_record_sim.test)
  add_rostest(test/test_replay_controllers.test)
  # The same with a 0.2 ms lockstep timeout: the recording holds republished states and re-sent
  # answers (README.md "Replay").
  add_rostest(test/test_replay_controllers.test ARGS republish:=true)
endif()
