<!-- Plant in lockstep at real_time_factor 0 with a trivial command echo (hexa_model/CommandEcho),
     either in one nodelet manager or as two processes. Used by scripts/benchmark_plant.py. -->
<launch>
  <arg name="vehicle_file" default="$(find hexa_description)/config/hexa_x_paper.yaml"/>
  <arg name="separate_processes" default="false"/>
  <arg name="odom_decimation" default="10"/>
  <arg name="publish_clock" default="true"/>
  <group ns="hexa">
    <group unless="$(arg separate_processes)">
      <node pkg="nodelet" type="nodelet" name="manager" args="manager" output="screen"/>
      <node pkg="nodelet" type="nodelet" name="plant" args="load hexa_model/Plant manager" output="screen">
        <param name="vehicle_file" value="$(arg vehicle_file)"/>
        <param name="real_time_factor" value="0.0"/>
        <param name="odom_decimation" value="$(arg odom_decimation)"/>
        <param name="publish_clock" value="$(arg publish_clock)"/>
      </node>
      <node pkg="nodelet" type="nodelet" name="echo" args="load hexa_model/CommandEcho manager" output="screen">
        <param name="throttle" value="0.62"/>
      </node>
    </group>
    <group if="$(arg separate_processes)">
      <node pkg="nodelet" type="nodelet" name="plant" args="standalone hexa_model/Plant" output="screen">
        <param name="vehicle_file" value="$(arg vehicle_file)"/>
        <param name="real_time_factor" value="0.0"/>
        <param name="odom_decimation" value="$(arg odom_decimation)"/>
        <param name="publish_clock" value="$(arg publish_clock)"/>
      </node>
      <node pkg="nodelet" type="nodelet" name="echo" args="standalone hexa_model/CommandEcho" output="screen">
        <param name="throttle" value="0.62"/>
      </node>
    </group>
  </group>
</launch>
