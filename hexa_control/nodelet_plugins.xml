<library path="lib/libhexa_control_nodelets">
  <class name="hexa_control/Attitude" type="hexa_control::AttitudeNodelet" base_class_type="nodelet::Nodelet">
    <description>Outer loop: attitude_setpoint (+ altitude) + state -> rate_setpoint (body rates and the
      thrust of the altitude PID) + attitude_status. DI (Zhao, Wang and Dong 2016, eqs. 16-17) or the
      lecture's Euler PID; live gains via dynamic_reconfigure.</description>
  </class>
  <class name="hexa_control/Rate" type="hexa_control::RateNodelet" base_class_type="nodelet::Nodelet">
    <description>Inner loop: rate_setpoint + state (+ allocation_status of step k-1) -> torque_thrust +
      rate_status. DI with adaptive vector (eqs. 18-23) or the lecture's rate PID; altitude PID in
      rate mode; live gains via dynamic_reconfigure.</description>
  </class>
  <class name="hexa_control/Position" type="hexa_control::PositionNodelet" base_class_type="nodelet::Nodelet">
    <description>Position loop (lecture 11 section 2): position_setpoint (PoseStamped) or a circle
      trajectory + state -> attitude_setpoint (Euler angles + direct thrust) + position_status.
      Cascade, traditional PD or rotation-matrix controller, sat or sat_gd; live via
      dynamic_reconfigure.</description>
  </class>
</library>
