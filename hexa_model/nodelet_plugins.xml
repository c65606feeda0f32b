<library path="lib/libhexa_model_nodelets">
  <class name="hexa_model/Plant" type="hexa_model::PlantNodelet" base_class_type="nodelet::Nodelet">
    <description>Multirotor plant: RK4 rigid body + motors + ground contact in lockstep with the
      control chain; publishes state, odom, tf world->base_link, /clock and plant_status.</description>
  </class>
  <class name="hexa_model/CommandEcho" type="hexa_model::CommandEchoNodelet" base_class_type="nodelet::Nodelet">
    <description>Test/benchmark stand-in for the control chain: answers every state with a
      constant motor_cmd (~throttle).</description>
  </class>
</library>
