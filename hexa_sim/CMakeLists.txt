cmake_minimum_required(VERSION 3.10)
project(hexa_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Every warning is an error in our code; ROS, Boost and Eigen headers are included as SYSTEM.
add_compile_options(-Wall -Wextra -Werror)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS hexa_allocation hexa_control hexa_model hexa_msgs)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS hexa_allocation hexa_control hexa_model hexa_msgs
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# Pure library: the library stages of hexa_model, hexa_control and hexa_allocation wired as the
# lockstep graph (no ROS calls; hexa_msgs only for its header-only lockstep.h).
add_library(${PROJECT_NAME} src/lib/vehicle_loop.cpp)
target_link_libraries(${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME} ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The airframe files belong to hexa_description (found by package, devel or install space).
  find_package(hexa_description REQUIRED)
  file(GLOB HEXA_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.cpp)
  foreach(test_source ${HEXA_SIM_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    catkin_add_gtest(${test_name} ${test_source})
    target_link_libraries(${test_name} ${PROJECT_NAME} ${catkin_LIBRARIES} gtest_main)
    target_compile_definitions(${test_name}
      PRIVATE HEXA_CONFIG_DIR="${hexa_description_CONFIG_DIR}")
  endforeach()
  # Comparison tool (not a test): DI / DI without adaptation / PID on every library scenario,
  # one table (scripts/compare_controllers.sh).
  add_executable(compare_controllers src/tools/compare_controllers.cpp)
  target_link_libraries(compare_controllers ${PROJECT_NAME} ${catkin_LIBRARIES})
  target_compile_definitions(compare_controllers
    PRIVATE HEXA_CONFIG_DIR="${hexa_description_CONFIG_DIR}")
  install(TARGETS compare_controllers RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(PROGRAMS scripts/compare_controllers.sh DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
