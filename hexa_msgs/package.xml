<?xml version="1.0"?>
<package format="3">
  <name>hexa_msgs</name>
  <version>0.1.0</version>
  <description>Messages of the hexa topic contract, default topic names, Eigen conversions and
    the lockstep rules the stages apply (lockstep.h).</description>
  <maintainer email="dev@hexa.invalid">hexa developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>eigen</depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>rosunit</test_depend>
</package>
