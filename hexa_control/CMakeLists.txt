cmake_minimum_required(VERSION 3.10)
project(hexa_control)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Every warning is an error in our code; ROS, Boost and Eigen headers are included as SYSTEM.
add_compile_options(-Wall -Wextra -Werror)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS dynamic_reconfigure geometry_msgs hexa_model hexa_msgs
  nodelet pluginlib roscpp trajectory_msgs)
find_package(Eigen3 REQUIRED)

# Live gains of the nodelets (cfg/*.cfg, README "Live tuning").
generate_dynamic_reconfigure_options(cfg/Attitude.cfg cfg/Rate.cfg cfg/Position.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS dynamic_reconfigure geometry_msgs hexa_model hexa_msgs nodelet roscpp
    trajectory_msgs
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# Pure library: standard library + Eigen only. Every .cpp in src/lib belongs to it.
file(GLOB HEXA_CONTROL_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/lib/*.cpp)
add_library(${PROJECT_NAME} ${HEXA_CONTROL_LIB_SOURCES})

# Thin ROS wrappers (src/nodelets): message/parameter conversion around the library.
add_library(${PROJECT_NAME}_nodelets
  src/nodelets/attitude_nodelet.cpp
  src/nodelets/position_nodelet.cpp
  src/nodelets/rate_nodelet.cpp
)
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME} ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY cfg DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Library tests: each test/lib/test_*.cpp is one gtest executable. Closed-loop tests fly the
  # real plant and allocation libraries (hexa_model, hexa_allocation).
  find_package(hexa_allocation REQUIRED)
  # The airframe files belong to hexa_description (found by package, devel or install space).
  find_package(hexa_description REQUIRED)
  set(HEXA_CONFIG_DIR ${hexa_description_CONFIG_DIR})
  file(GLOB HEXA_CONTROL_LIB_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/lib/test_*.cpp)
  foreach(test_source ${HEXA_CONTROL_LIB_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    catkin_add_gtest(${test_name} ${test_source})
    target_include_directories(${test_name} PRIVATE test/lib)
    target_include_directories(${test_name} SYSTEM PRIVATE ${hexa_allocation_INCLUDE_DIRS})
    target_link_libraries(${test_name} ${PROJECT_NAME} ${catkin_LIBRARIES} ${hexa_allocation_LIBRARIES}
      gtest_main)
    target_compile_definitions(${test_name} PRIVATE HEXA_CONFIG_DIR="${HEXA_CONFIG_DIR}")
  endforeach()
  # Nodelet tests (test/ros): each *.test loads nodelets into a manager; python test nodes feed
  # synthetic states (or the real plant and allocation for the closed-loop smoke test).
  find_package(rostest REQUIRED)
  file(GLOB HEXA_CONTROL_ROS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*.test)
  foreach(ros_test ${HEXA_CONTROL_ROS_TESTS})
    add_rostest(${ros_test} DEPENDENCIES ${PROJECT_NAME}_nodelets)
  endforeach()
  # Every .cfg field mapped to the settings both ways, .cfg defaults = library defaults (no
  # master needed).
  catkin_add_gtest(test_settings_cfg test/ros/test_settings_cfg.cpp)
  target_link_libraries(test_settings_cfg ${PROJECT_NAME} ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_settings_cfg ${PROJECT_NAME}_gencfg)
endif()
