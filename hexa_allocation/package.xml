<?xml version="1.0"?>
<package format="3">
  <name>hexa_allocation</name>
  <version>0.1.0</version>
  <description>Control allocation and motor control for multirotors: effectiveness matrix from
    the rotor geometry, prioritized (lexicographic LP), sequential-desaturation, pseudo-inverse,
    WLS and airmode allocation on omega^2 with rank guard and rotor-failure handling, closed-loop PID and open-loop motor speed control
    (pure Eigen library), and the Allocation and MotorController nodelets.</description>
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
  <depend>diagnostic_msgs</depend>
  <!-- coinor Clp: reference LP of bench_allocation and the tests (not the library) -->
  <depend>coinor-libclp-dev</depend>
  <test_depend>hexa_description</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
