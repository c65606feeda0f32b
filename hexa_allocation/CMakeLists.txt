cmake_minimum_required(VERSION 3.10)
project(hexa_allocation)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Every warning is an error in our code; ROS, Boost and Eigen headers are included as SYSTEM.
add_compile_options(-Wall -Wextra -Werror)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs dynamic_reconfigure hexa_model hexa_msgs
  nodelet pluginlib roscpp)
find_package(Eigen3 REQUIRED)
# coinor Clp: the reference LP of the benchmark and the tests only (never the library/nodelets).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED clp)

generate_dynamic_reconfigure_options(cfg/Allocation.cfg cfg/MotorController.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS diagnostic_msgs dynamic_reconfigure hexa_model hexa_msgs nodelet roscpp
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# Pure library: standard library + Eigen (+ hexa_model's VehicleParams). No ROS.
add_library(${PROJECT_NAME}
  src/lib/bounded_lp.cpp
  src/lib/comparison_allocators.cpp
  src/lib/control_allocator.cpp
  src/lib/effectiveness.cpp
  src/lib/motor_controller.cpp
  src/lib/prioritized_allocator.cpp
  src/lib/small_lp.cpp
  src/lib/stage_settings.cpp
)
target_link_libraries(${PROJECT_NAME} ${hexa_model_LIBRARIES})

# Thin nodelets: messages and parameters in, library calls, messages out.
add_library(${PROJECT_NAME}_nodelets
  src/nodelets/allocation_nodelet.cpp
  src/nodelets/motor_controller_nodelet.cpp
)
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

# Benchmark of quality and time against the Clp reference LP (prints a table):
#   rosrun hexa_allocation bench_allocation $(rospack find hexa_description)/config
add_executable(bench_allocation src/tools/bench_allocation.cpp)
target_include_directories(bench_allocation SYSTEM PRIVATE ${CLP_INCLUDE_DIRS})
target_link_libraries(bench_allocation ${PROJECT_NAME} ${CLP_LIBRARIES})

install(TARGETS bench_allocation ${PROJECT_NAME} ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY cfg DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # The airframe files belong to hexa_description (found by package, devel or install space).
  find_package(hexa_description REQUIRED)

  foreach(test_name test_allocator test_determinism test_effectiveness test_finite
      test_motor_controller)
    catkin_add_gtest(${test_name} test/${test_name}.cpp)
    target_link_libraries(${test_name} ${PROJECT_NAME} gtest_main)
    target_compile_definitions(${test_name} PRIVATE HEXA_CONFIG_DIR="${hexa_description_CONFIG_DIR}")
  endforeach()

  # Every .cfg field mapped to the settings both ways, .cfg defaults = library defaults.
  catkin_add_gtest(test_stage_settings_cfg test/test_stage_settings_cfg.cpp)
  target_link_libraries(test_stage_settings_cfg ${PROJECT_NAME} ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_stage_settings_cfg ${PROJECT_NAME}_gencfg)

  # The prioritized strategy and the controllability check against the Clp reference LP.
  catkin_add_gtest(test_prioritized test/test_prioritized.cpp)
  target_include_directories(test_prioritized PRIVATE src/tools)
  target_include_directories(test_prioritized SYSTEM PRIVATE ${CLP_INCLUDE_DIRS})
  target_link_libraries(test_prioritized ${PROJECT_NAME} ${CLP_LIBRARIES} gtest_main)
  target_compile_definitions(test_prioritized PRIVATE HEXA_CONFIG_DIR="${hexa_description_CONFIG_DIR}")

  # rostest with a gtest node (add_rostest_gtest cannot pass launch arguments).
  add_executable(test_allocation_nodelets EXCLUDE_FROM_ALL test/test_allocation_nodelets.cpp)
  target_include_directories(test_allocation_nodelets SYSTEM PRIVATE ${GTEST_INCLUDE_DIRS})
  target_link_libraries(test_allocation_nodelets ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
  if(TARGET tests)
    add_dependencies(tests test_allocation_nodelets)
  endif()
  add_rostest(test/allocation_nodelets.test
    ARGS vehicle_file:=${hexa_description_CONFIG_DIR}/hexa_x_paper.yaml
    DEPENDENCIES test_allocation_nodelets)
  add_dependencies(test_allocation_nodelets ${PROJECT_NAME}_gencfg ${PROJECT_NAME}_nodelets)
endif()
