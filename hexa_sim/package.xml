<?xml version="1.0"?>
<package format="3">
  <name>hexa_sim</name>
  <version>0.1.0</version>
  <description>In-process vehicle loop: the chain sim.launch builds (plant, position / attitude /
    rate stages, allocation, motor controller) stepped in one thread without ROS, from the same
    airframe files, parameters and scenario events, bit-identical to the lockstep ROS graph.
    Used by the closed-loop tests, fig10_library, the benchmark and the Python tools.</description>
  <maintainer email="hexa@example.com">hexa</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>hexa_allocation</depend>
  <depend>hexa_control</depend>
  <depend>hexa_model</depend>
  <!-- hexa_msgs/lockstep.h (ROS-free stamps and state guard, header-only). -->
  <depend>hexa_msgs</depend>
  <test_depend>hexa_description</test_depend>
  <test_depend>rosunit</test_depend>
</package>
