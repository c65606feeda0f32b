<?xml version="1.0"?>
<package format="3">
  <name>hexa_control</name>
  <version>0.1.0</version>
  <description>Flight controllers: dynamic-inversion attitude and rate loops with adaptive vector
    (Zhao, Wang and Dong 2016), altitude PID, the lecture's Euler PID cascade as baseline, position
    control and rotation-matrix attitude control (Quan, lecture 11). Pure Eigen library with thin
    nodelets.</description>
  <maintainer email="dev@hexa.invalid">hexa developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>hexa_model</depend>
  <depend>hexa_msgs</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>geometry_msgs</depend>
  <depend>trajectory_msgs</depend>
  <test_depend>hexa_allocation</test_depend>
  <test_depend>hexa_description</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
