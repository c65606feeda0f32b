cmake_minimum_required(VERSION 3.10)
project(hexa_allocation)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS hexa_model hexa_msgs roscpp nodelet pluginlib
  dynamic_reconfigure diagnostic_msgs)
find_package(Eigen3 REQUIRED)

generate_dynamic_reconfigure_options(cfg/Allocation.cfg cfg/MotorController.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES hexa_allocation
  CATKIN_DEPENDS hexa_model hexa_msgs roscpp nodelet dynamic_reconfigure diagnostic_msgs
  DEPENDS EIGEN3
)

# Pure library: standard library + Eigen (+ hexa_model's VehicleParams). No ROS.
add_library(hexa_allocation
  src/lib/effectiveness.cpp
  src/lib/control_allocator.cpp
  src/lib/small_lp.cpp
  src/lib/motor_controller.cpp
)
target_include_directories(hexa_allocation PUBLIC include ${EIGEN3_INCLUDE_DIRS}
  ${hexa_model_INCLUDE_DIRS})
target_link_libraries(hexa_allocation ${hexa_model_LIBRARIES})

# Thin nodelets: messages and parameters in, library calls, messages out.
add_library(hexa_allocation_nodelets
  src/nodelets/allocation_nodelet.cpp
  src/nodelets/motor_controller_nodelet.cpp
)
target_include_directories(hexa_allocation_nodelets PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(hexa_allocation_nodelets hexa_allocation ${catkin_LIBRARIES})
add_dependencies(hexa_allocation_nodelets ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

# Benchmark of the allocation time (prints a table): rosrun hexa_allocation bench_allocation <config dir>
add_executable(bench_allocation src/tools/bench_allocation.cpp)
target_link_libraries(bench_allocation hexa_allocation)

install(TARGETS hexa_allocation hexa_allocation_nodelets bench_allocation
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY cfg DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # The airframe files live in hexa_bringup/config (DESIGN.md); tests read them from the source tree.
  set(HEXA_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../hexa_bringup/config)

  foreach(test_name test_effectiveness test_allocator test_motor_controller)
    catkin_add_gtest(${test_name} test/${test_name}.cpp)
    target_link_libraries(${test_name} hexa_allocation gtest_main)
    target_compile_definitions(${test_name} PRIVATE HEXA_CONFIG_DIR="${HEXA_CONFIG_DIR}")
  endforeach()

  # rostest with a gtest node (add_rostest_gtest cannot pass launch arguments).
  add_executable(test_allocation_nodelets EXCLUDE_FROM_ALL test/test_allocation_nodelets.cpp)
  target_include_directories(test_allocation_nodelets PRIVATE ${GTEST_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_allocation_nodelets ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
  if(TARGET tests)
    add_dependencies(tests test_allocation_nodelets)
  endif()
  add_rostest(test/allocation_nodelets.test
    ARGS vehicle_file:=${HEXA_CONFIG_DIR}/hexa_x_paper.yaml
    DEPENDENCIES test_allocation_nodelets)
  add_dependencies(test_allocation_nodelets hexa_allocation_nodelets ${PROJECT_NAME}_gencfg)
endif()
