<?xml version="1.0"?>
<package format="3">
  <name>hexa_model</name>
  <version>0.1.0</version>
  <description>Multirotor plant: vehicle parameters, 6-DOF rigid body with rotor gyroscopic
    effects and drag, first-order motor model, RK4 integration, ground contact (pure Eigen
    library), and the lockstep plant nodelet publishing state, odom, tf and /clock.</description>
  <maintainer email="dev@hexa.invalid">hexa developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>roscpp</depend>
  <depend>dynamic_reconfigure</depend>  <!-- include/hexa_model/ros/reconfigure_server.h -->
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>hexa_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2_ros</depend>
  <exec_depend>rospy</exec_depend>      <!-- scripts/benchmark_plant.py -->
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>hexa_description</exec_depend>  <!-- launch/benchmark_lockstep.launch -->
  <test_depend>hexa_description</test_depend>
  <test_depend>python3-rospkg</test_depend>  <!-- test/test_plant_startup.py -->
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
