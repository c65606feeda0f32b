<?xml version="1.0"?>
<package format="3">
  <name>hexa_rviz</name>
  <version>0.1.0</version>
  <description>rviz display config and marker publisher for hexa: body and arms, rotor discs
    coloured by speed (saturated and failed rotors distinct), thrust arrows, a ghost of the
    commanded attitude, the position setpoint and the flown trail (pure Eigen geometry library
    + nodelet hexa_rviz/Markers), and a headless Xvfb screenshot check.</description>
  <maintainer email="dev@hexa.invalid">hexa developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>hexa_msgs</depend>
  <depend>hexa_model</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <exec_depend>hexa_description</exec_depend>  <!-- scripts/rviz_screenshot.py default airframe -->
  <exec_depend>rviz</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>hexa_description</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>
  <test_depend>python3-numpy</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
