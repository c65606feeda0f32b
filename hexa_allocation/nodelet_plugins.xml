<library path="lib/libhexa_allocation_nodelets">
  <class name="hexa_allocation/Allocation" type="hexa_allocation::AllocationNodelet"
         base_class_type="nodelet::Nodelet">
    <description>torque_thrust -> rotor_speed_cmd + allocation_status; rotor faults from rotor_fault.</description>
  </class>
  <class name="hexa_allocation/MotorController" type="hexa_allocation::MotorControllerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>rotor_speed_cmd + state (paired by step) -> motor_cmd (closed-loop PID or open loop).</description>
  </class>
</library>
