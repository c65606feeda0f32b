cmake_minimum_required(VERSION 3.10)
project(hexa_msgs)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)
find_package(Eigen3 REQUIRED)

add_message_files(FILES
  PlantState.msg
  PlantStatus.msg
  AttitudeSetpoint.msg
  RateSetpoint.msg
  TorqueThrust.msg
  RotorSpeeds.msg
  MotorCommand.msg
  RotorFault.msg
  AllocationStatus.msg
  ControllerStatus.msg
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS message_runtime std_msgs geometry_msgs
  DEPENDS EIGEN3
)

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
  catkin_add_gtest(test_hexa_msgs test/test_conversions.cpp test/test_step_pairing.cpp
    test/test_lockstep.cpp)
  target_link_libraries(test_hexa_msgs gtest_main)
  add_dependencies(test_hexa_msgs ${PROJECT_NAME}_generate_messages_cpp)
endif()
