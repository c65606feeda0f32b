<?xml version="1.0"?>
<package format="3">
  <name>hexa_bringup</name>
  <version>0.1.0</version>
  <description>One-command simulation of the hexa nodelet suite: sim.launch (one vehicle, every
    control mode, one manager or one process per stage), multi.launch (several vehicles), the
    a scenario player (timed setpoints in sim time), a console status line, and
    the lossless recorder, bag analysis, replay and benchmark tools, and the Monte Carlo
    campaign runner (dask.distributed) with its report.</description>
  <maintainer email="dev@hexa.invalid">hexa developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <!-- hexa_bringup._native (src/python/native.cpp) exposes hexa_control's C++ to the tools. -->
  <build_depend>pybind11-dev</build_depend>
  <build_depend>python3-dev</build_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>hexa_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>rosbag</depend>
  <depend>rosbag_storage</depend>
  <depend>topic_tools</depend>
  <depend>nav_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>std_msgs</depend>

  <!-- The stages sim.launch loads. -->
  <depend>hexa_model</depend>
  <depend>hexa_allocation</depend>
  <depend>hexa_control</depend>
  <!-- The in-process vehicle loop (benchmark, hexa_bringup._native.VehicleLoop). -->
  <depend>hexa_sim</depend>
  <!-- The airframe files (launch/vehicle.launch, tests, benchmark_graph). -->
  <exec_depend>hexa_description</exec_depend>
  <exec_depend>hexa_rviz</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosgraph</exec_depend>  <!-- network.py: the loopback check -->
  <exec_depend>rosnode</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- campaign: the runner (dask.distributed), its progress bar and the report's plots. -->
  <exec_depend>python3-distributed</exec_depend>
  <exec_depend>python3-dask</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>hexa_description</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>roslaunch</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
