cmake_minimum_required(VERSION 3.10)
project(hexa_test)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Every warning is an error in our code; ROS, Boost and Eigen headers are included as SYSTEM.
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED)
catkin_package()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(hexa_allocation REQUIRED)
  find_package(hexa_control REQUIRED)
  find_package(hexa_description REQUIRED)
  find_package(hexa_model REQUIRED)
  find_package(Eigen3 REQUIRED)

  find_package(hexa_sim REQUIRED)
  # The in-process vehicle loop (hexa_sim) flying the scenario of
  # hexa_bringup/scenarios/paper_fig10.yaml, for the ROS-vs-library comparison.
  add_executable(fig10_library src/fig10_library.cpp)
  target_include_directories(fig10_library SYSTEM PRIVATE ${hexa_sim_INCLUDE_DIRS}
    ${EIGEN3_INCLUDE_DIR})
  target_link_libraries(fig10_library ${hexa_sim_LIBRARIES})
  target_compile_definitions(fig10_library PRIVATE HEXA_CONFIG_DIR="${hexa_description_CONFIG_DIR}")
  set_target_properties(fig10_library PROPERTIES EXCLUDE_FROM_ALL FALSE)
  install(TARGETS fig10_library RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

  # The in-process vehicle loop (hexa_sim) against the golden bags, field by field and bit for bit
  # (nodes/test_golden_loop.py; no ROS master: rosunit writes a JUnit file into test_results).
  catkin_run_tests_target("pyunit" test_golden_loop "pyunit-test_golden_loop.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/nodes/test_golden_loop.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_golden_loop.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/nodes)

  # Closed-loop motors fly every scenario with every rate controller on every airframe, in the
  # in-process loop (nodes/test_inner_loop_scenarios.py, issue 10; no ROS master).
  catkin_run_tests_target("pyunit" test_inner_loop_scenarios "pyunit-test_inner_loop_scenarios.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/nodes/test_inner_loop_scenarios.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_inner_loop_scenarios.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/nodes)

  # The hover-thrust estimator holds Fig. 10's altitude on mass / inertia / T_m mismatched plants,
  # every controller and airframe, from hover and off trim (nodes/test_hover_thrust.py, issue 13;
  # no ROS master).
  catkin_run_tests_target("pyunit" test_hover_thrust "pyunit-test_hover_thrust.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/nodes/test_hover_thrust.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_hover_thrust.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/nodes)

  # The environment models and the adaptation options in the in-process loop
  # (nodes/test_environment_loop.py, issue 13; no ROS master).
  catkin_run_tests_target("pyunit" test_environment_loop "pyunit-test_environment_loop.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/nodes/test_environment_loop.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_environment_loop.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/nodes)

  # One rostest per launch/*.test (each starts sim.launch; see README.md).
  file(GLOB HEXA_SYSTEM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/launch/*.test)
  foreach(system_test ${HEXA_SYSTEM_TESTS})
    add_rostest(${system_test} DEPENDENCIES fig10_library)
  endforeach()

  # Record -> replay of each scenario kind (launch_args/replay_scenario.test): the paper's Fig. 10,
  # attitude steps with a push and a rotor fault, rate steps on another airframe, position mode
  # with a streamed circle on the quad, the circle sent as one trajectory message, a user's own
  # messages during the run, and a run whose
  # plant republished states (lockstep timeouts). With the default closed-loop motors (issue 10)
  # every scenario of hexa_bringup flies on the paper airframe under DI without touching the
  # ground; max_sag is nodes/test_inner_loop_scenarios.py's bound for it (measured + 20 % + 1 mm;
  # re-measured with the hover-thrust estimator of issue 13).
  set(HEXA_REPLAY_CASES
    "test_scenario:=hover_timed mode:=attitude max_sag:=0.001"
    "scenario:=paper_fig9 mode:=rate max_sag:=0.1108"
    "scenario:=rotor_failure mode:=attitude max_sag:=0.0094"
    "scenario:=disturbance mode:=attitude max_sag:=0.001"
    "scenario:=circle mode:=position max_sag:=0.0012"
    "scenario:=waypoints mode:=position max_sag:=0.0137"
    "scenario:=paper_fig10 mode:=attitude max_sag:=0.0021"
    "test_scenario:=pace mode:=attitude"
    "test_scenario:=golden_rate mode:=rate airframe:=hexa_plus_lecture"
    "test_scenario:=golden_position mode:=position airframe:=quad_x controller:=pid"
    "test_scenario:=user_input mode:=attitude user_input:=true real_time_factor:=1"
    "scenario:=paper_fig8 mode:=rate lockstep_timeout:=0.0002 max_sag:=0.001"
    "scenario:=waypoints mode:=position environment:=outdoor")
  # Trajectory tracking (issue 11): bounds = measured + margin (test/README.md).
  set(HEXA_TRACKING_CASES
    "scenario:=circle airframe:=hexa_x_paper max_rms:=0.010 max_error:=0.012"
    "scenario:=circle airframe:=hexa_plus_lecture max_rms:=0.017 max_error:=0.020"
    "scenario:=circle airframe:=quad_x max_rms:=0.018 max_error:=0.021"
    "scenario:=figure8 airframe:=hexa_x_paper max_rms:=0.036 max_error:=0.052"
    "scenario:=minsnap airframe:=hexa_x_paper max_rms:=0.040 max_error:=0.075"
    "scenario:=helix airframe:=hexa_x_paper max_rms:=0.016 max_error:=0.019 max_yaw_deg:=0.4")
  foreach(tracking_case ${HEXA_TRACKING_CASES})
    separate_arguments(tracking_args UNIX_COMMAND "${tracking_case}")
    add_rostest(launch_args/trajectory_tracking.test ARGS ${tracking_args})
  endforeach()

  foreach(replay_case ${HEXA_REPLAY_CASES})
    separate_arguments(replay_args UNIX_COMMAND "${replay_case}")
    add_rostest(launch_args/replay_scenario.test ARGS ${replay_args})
  endforeach()
endif()
