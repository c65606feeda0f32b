cmake_minimum_required(VERSION 3.10)
project(hexa_rviz)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib hexa_msgs hexa_model
  geometry_msgs std_msgs visualization_msgs)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES hexa_rviz
  CATKIN_DEPENDS roscpp nodelet hexa_msgs hexa_model geometry_msgs std_msgs visualization_msgs
  DEPENDS EIGEN3
)

include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# Pure library: marker geometry and colours (standard library + Eigen + hexa_model's params).
add_library(hexa_rviz src/lib/marker_geometry.cpp)
target_link_libraries(hexa_rviz ${hexa_model_LIBRARIES})

add_library(hexa_rviz_nodelets src/nodelets/markers_nodelet.cpp)
target_link_libraries(hexa_rviz_nodelets hexa_rviz ${catkin_LIBRARIES})
add_dependencies(hexa_rviz_nodelets ${catkin_EXPORTED_TARGETS})

install(TARGETS hexa_rviz hexa_rviz_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config launch doc DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/fake_vehicle.py scripts/rviz_screenshot.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)
  # The airframe files live in hexa_bringup/config (DESIGN.md); tests read them from the source tree.
  set(HEXA_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../hexa_bringup/config)
  catkin_add_gtest(test_marker_geometry test/test_marker_geometry.cpp)
  target_link_libraries(test_marker_geometry hexa_rviz gtest_main)
  target_compile_definitions(test_marker_geometry PRIVATE HEXA_CONFIG_DIR="${HEXA_CONFIG_DIR}")

  add_rostest_gtest(test_markers_nodelet test/markers_nodelet.test test/test_markers_nodelet.cpp)
  target_link_libraries(test_markers_nodelet ${catkin_LIBRARIES})
  add_dependencies(test_markers_nodelet hexa_rviz_nodelets ${catkin_EXPORTED_TARGETS})

  # Headless rviz: Xvfb + software GL, screenshot, checks the vehicle is drawn.
  add_rostest(test/screenshot.test)
endif()
