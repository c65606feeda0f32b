<library path="lib/libhexa_rviz_nodelets">
  <class name="hexa_rviz/Markers" type="hexa_rviz::MarkersNodelet" base_class_type="nodelet::Nodelet">
    <description>Publishes the vehicle as a visualization_msgs/MarkerArray on `markers`: body,
      arms, rotor discs coloured by speed (saturated / failed distinct), thrust arrows, attitude
      setpoint ghost, position setpoint and flown trail, in the world frame.</description>
  </class>
</library>
