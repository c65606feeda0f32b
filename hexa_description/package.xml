<?xml version="1.0"?>
<package format="3">
  <name>hexa_description</name>
  <version>0.1.0</version>
  <description>Airframe files of the hexa suite (config/&lt;airframe&gt;.yaml: mass, inertia,
    rotor geometry, motor model and limits), found by package: $(find hexa_description) in launch
    files, rospkg in Python, hexa_description_CONFIG_DIR after find_package in CMake.</description>
  <maintainer email="dev@hexa.invalid">hexa developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
</package>
