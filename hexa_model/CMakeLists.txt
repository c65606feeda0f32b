cmake_minimum_required(VERSION 3.10)
project(hexa_model)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib hexa_msgs geometry_msgs nav_msgs
  rosgraph_msgs std_msgs tf2_ros)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES hexa_model
  CATKIN_DEPENDS roscpp nodelet hexa_msgs geometry_msgs nav_msgs rosgraph_msgs std_msgs tf2_ros
  DEPENDS EIGEN3
)

# Pure library: standard library + Eigen (+ yaml-cpp for the airframe file reader). No ROS.
add_library(hexa_model
  src/lib/vehicle_params.cpp
  src/lib/vehicle_params_io.cpp
  src/lib/rotation.cpp
  src/lib/motor_model.cpp
  src/lib/multirotor_plant.cpp
  src/lib/lockstep_scheduler.cpp
  src/lib/timed_input_queue.cpp
  src/lib/plant_inputs.cpp
)
target_include_directories(hexa_model PUBLIC include)
target_include_directories(hexa_model SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(hexa_model PRIVATE yaml-cpp)

# Thin ROS wrappers.
add_library(hexa_model_nodelets
  src/nodelets/plant_nodelet.cpp
  src/nodelets/command_echo_nodelet.cpp
)
target_include_directories(hexa_model_nodelets PRIVATE include)
target_include_directories(hexa_model_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(hexa_model_nodelets hexa_model ${catkin_LIBRARIES})
add_dependencies(hexa_model_nodelets ${catkin_EXPORTED_TARGETS})

# Benchmark tool (library step cost), run by scripts/benchmark_plant.py.
add_executable(plant_step_benchmark src/tools/plant_step_benchmark.cpp)
target_link_libraries(plant_step_benchmark hexa_model)

install(TARGETS hexa_model hexa_model_nodelets plant_step_benchmark
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/benchmark_plant.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The airframe files live in hexa_bringup/config (DESIGN.md); tests read them from the source tree.
  set(HEXA_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../hexa_bringup/config)
  foreach(test_name test_vehicle_params test_rotation_motor test_plant test_lockstep_scheduler
      test_timed_input_queue test_plant_inputs)
    catkin_add_gtest(${test_name} test/${test_name}.cpp)
    target_link_libraries(${test_name} hexa_model gtest_main)
    target_compile_definitions(${test_name} PRIVATE HEXA_CONFIG_DIR="${HEXA_CONFIG_DIR}")
  endforeach()

  # Nodelet tier: the plant loaded into a manager (rostest picks a free master port).
  find_package(rostest REQUIRED)
  add_rostest(test/plant_hz.test DEPENDENCIES hexa_model_nodelets)
  add_rostest(test/plant_startup.test DEPENDENCIES hexa_model_nodelets)
  add_rostest(test/plant_clearance.test DEPENDENCIES hexa_model_nodelets)
  # gtest nodes with their own main() (ros::init): test/<name>.test runs test/test_<name>.cpp.
  foreach(name plant_lockstep plant_bad_input)
    add_rostest_gtest(test_${name} test/${name}.test test/test_${name}.cpp)
    target_include_directories(test_${name} PRIVATE include)
    target_include_directories(test_${name} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(test_${name} hexa_model ${catkin_LIBRARIES} gtest)
    add_dependencies(test_${name} hexa_model_nodelets ${catkin_EXPORTED_TARGETS})
  endforeach()
endif()
