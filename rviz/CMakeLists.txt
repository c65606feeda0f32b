cmake_minimum_required(VERSION 3.10)
project(hexa_rviz)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Every warning is an error in our code; ROS, Boost and Eigen headers are included as SYSTEM.
add_compile_options(-Wall -Wextra -Werror)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS geometry_msgs hexa_model hexa_msgs nodelet pluginlib roscpp
  std_msgs visualization_msgs)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS geometry_msgs hexa_model hexa_msgs nodelet roscpp std_msgs visualization_msgs
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# Pure library: marker geometry and colours (standard library + Eigen + hexa_model's params).
add_library(${PROJECT_NAME} src/lib/marker_geometry.cpp)
target_link_libraries(${PROJECT_NAME} ${hexa_model_LIBRARIES})

add_library(${PROJECT_NAME}_nodelets src/nodelets/marker_array.cpp src/nodelets/markers_nodelet.cpp)
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME} ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config doc launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/fake_vehicle.py scripts/rviz_screenshot.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)
  # The airframe files belong to hexa_description (found by package, devel or install space).
  find_package(hexa_description REQUIRED)
  catkin_add_gtest(test_marker_geometry test/test_marker_geometry.cpp)
  target_link_libraries(test_marker_geometry ${PROJECT_NAME} gtest_main)
  target_compile_definitions(test_marker_geometry PRIVATE
    HEXA_CONFIG_DIR="${hexa_description_CONFIG_DIR}")

  add_rostest_gtest(test_markers_nodelet test/markers_nodelet.test test/test_markers_nodelet.cpp)
  target_link_libraries(test_markers_nodelet ${catkin_LIBRARIES})
  add_dependencies(test_markers_nodelet ${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})

  # Headless rviz: Xvfb + software GL, screenshot, checks the vehicle is drawn.
  add_rostest(test/screenshot.test)
endif()
