<?xml version="1.0"?>
<package format="3">
  <name>hexa_test</name>
  <version>0.1.0</version>
  <description>System tests of the hexa suite: the whole ROS graph (sim.launch) flown in every
    control mode, live retuning with dynamic_reconfigure, Fig. 10 against the library-level loop,
    one manager against one process per stage, record -> analyze -> replay, rotor failure.</description>
  <maintainer email="hexa@example.com">hexa</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>python3-rospkg</test_depend>
  <test_depend>hexa_sim</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>nodelet</test_depend>
  <test_depend>dynamic_reconfigure</test_depend>
  <test_depend>geometry_msgs</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>hexa_msgs</test_depend>
  <test_depend>hexa_model</test_depend>
  <test_depend>hexa_allocation</test_depend>
  <test_depend>hexa_control</test_depend>
  <test_depend>hexa_bringup</test_depend>
  <test_depend>hexa_description</test_depend>
  <test_depend>hexa_rviz</test_depend>
  <test_depend>eigen</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-matplotlib</test_depend>
</package>
