cmake_minimum_required(VERSION 3.10)
project(hexa_model)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Every warning is an error in our code; ROS, Boost and Eigen headers are included as SYSTEM.
add_compile_options(-Wall -Wextra -Werror)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS dynamic_reconfigure geometry_msgs hexa_msgs nav_msgs nodelet
  pluginlib roscpp rosgraph_msgs std_msgs tf2_ros)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS dynamic_reconfigure geometry_msgs hexa_msgs nav_msgs nodelet roscpp rosgraph_msgs
    std_msgs tf2_ros
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# Pure library: standard library + Eigen (+ yaml-cpp for the airframe and environment file readers). No ROS.
add_library(${PROJECT_NAME}
  src/lib/environment.cpp
  src/lib/environment_io.cpp
  src/lib/lockstep_scheduler.cpp
  src/lib/motor_model.cpp
  src/lib/multirotor_plant.cpp
  src/lib/plant_inputs.cpp
  src/lib/random_source.cpp
  src/lib/rotation.cpp
  src/lib/sensor_model.cpp
  src/lib/timed_input_queue.cpp
  src/lib/vehicle_params.cpp
  src/lib/vehicle_params_io.cpp
  src/lib/wind.cpp
)
target_link_libraries(${PROJECT_NAME} PRIVATE yaml-cpp)

# Thin ROS wrappers.
add_library(${PROJECT_NAME}_nodelets
  src/nodelets/command_echo_nodelet.cpp
  src/nodelets/plant_nodelet.cpp
)
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})

# Benchmark tool (library step cost), run by scripts/benchmark_plant.py.
add_executable(plant_step_benchmark src/tools/plant_step_benchmark.cpp)
target_link_libraries(plant_step_benchmark ${PROJECT_NAME})

install(TARGETS ${PROJECT_NAME} ${PROJECT_NAME}_nodelets plant_step_benchmark
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/benchmark_plant.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The airframe files belong to hexa_description (found by package, devel or install space).
  find_package(hexa_description REQUIRED)
  foreach(test_name test_lockstep_scheduler test_plant test_plant_inputs test_rotation_motor
      test_timed_input_queue test_vehicle_params test_environment)
    catkin_add_gtest(${test_name} test/${test_name}.cpp)
    target_link_libraries(${test_name} ${PROJECT_NAME} gtest_main)
    target_compile_definitions(${test_name} PRIVATE HEXA_CONFIG_DIR="${hexa_description_CONFIG_DIR}")
  endforeach()

  # Nodelet tier: the plant loaded into a manager (rostest picks a free master port).
  find_package(rostest REQUIRED)
  add_rostest(test/plant_clearance.test DEPENDENCIES ${PROJECT_NAME}_nodelets)
  add_rostest(test/plant_hz.test DEPENDENCIES ${PROJECT_NAME}_nodelets)
  add_rostest(test/plant_startup.test DEPENDENCIES ${PROJECT_NAME}_nodelets)
  # gtest nodes with their own main() (ros::init): test/<name>.test runs test/test_<name>.cpp.
  foreach(name plant_bad_input plant_lockstep)
    add_rostest_gtest(test_${name} test/${name}.test test/test_${name}.cpp)
    target_link_libraries(test_${name} ${PROJECT_NAME} ${catkin_LIBRARIES} gtest)
    add_dependencies(test_${name} ${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})
  endforeach()
endif()
