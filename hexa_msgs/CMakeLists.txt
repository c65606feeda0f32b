cmake_minimum_required(VERSION 3.10)
project(hexa_msgs)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Every warning is an error in our code; ROS, Boost and Eigen headers are included as SYSTEM.
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS geometry_msgs message_generation std_msgs)
find_package(Eigen3 REQUIRED)

add_message_files(FILES
  AllocationStatus.msg
  AttitudeSetpoint.msg
  ControllerStatus.msg
  FlatPoint.msg
  FlatTrajectory.msg
  InputApplied.msg
  MotorCommand.msg
  PlantState.msg
  PlantStatus.msg
  RateSetpoint.msg
  RotorFault.msg
  RotorSpeeds.msg
  TorqueThrust.msg
)
generate_messages(DEPENDENCIES geometry_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS geometry_msgs message_runtime std_msgs
  DEPENDS EIGEN3
)

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  include_directories(include)
  include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
  catkin_add_gtest(test_${PROJECT_NAME} test/test_conversions.cpp test/test_lockstep.cpp)
  target_link_libraries(test_${PROJECT_NAME} gtest_main)
  add_dependencies(test_${PROJECT_NAME} ${PROJECT_NAME}_generate_messages_cpp)
endif()
