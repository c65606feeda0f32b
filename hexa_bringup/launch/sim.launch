<?xml version="1.0"?>
<!-- One simulated hexacopter, flown in the chosen control mode. Defaults: the paper's
     hexacopter, attitude mode, DI controller, lockstep paced to wall time, one nodelet manager,
     hovering where it starts (1 m). Every argument: hexa_bringup/README.md.
       roslaunch hexa_bringup sim.launch
       roslaunch hexa_bringup sim.launch mode:=rate scenario:=paper_fig8 shutdown_after:=true
       roslaunch hexa_bringup sim.launch controller:=pid plant_airframe:=my_heavier_copy rviz:=true -->
<launch>
  <!-- Loopback unless the user set ROS_IP or ROS_HOSTNAME: every node's servers bind to
       127.0.0.1 (ROS 1 has no authentication; README "Network"). The master is started before
       this file is read: roslaunch without ROS_IP binds it to all interfaces, and the status
       line warns about it. -->
  <env name="ROS_IP" value="$(optenv ROS_IP 127.0.0.1)"/>
  <!-- vehicle -->
  <arg name="ns" default="hexa"/>
  <arg name="airframe" default="hexa_x_paper"/>
  <arg name="plant_airframe" default="$(arg airframe)"/>
  <arg name="x" default="0.0"/>
  <arg name="y" default="0.0"/>
  <arg name="z" default="1.0"/>
  <arg name="yaw" default="0.0"/>
  <!-- Initial roll and pitch (rad) and body rates p, q, r (rad/s) of the plant; 0 = level, at rest. -->
  <arg name="roll" default="0.0"/>
  <arg name="pitch" default="0.0"/>
  <arg name="p" default="0.0"/>
  <arg name="q" default="0.0"/>
  <arg name="r" default="0.0"/>
  <!-- A YAML file of the stages' starting settings (their dynamic_reconfigure fields), e.g.
       `rate: {adaptive: false}`; empty = the cfg defaults. -->
  <arg name="settings" default=""/>
  <!-- Wind, battery drain and sensor errors: a name of hexa_bringup/environments (gusty,
       noisy_sensors, ...) or a YAML file (hexa_model/README.md "Environment"); empty = nominal. -->
  <arg name="environment" default=""/>
  <!-- control -->
  <arg name="mode" default="attitude"/>
  <arg name="controller" default="di"/>
  <arg name="altitude" default=""/>
  <arg name="use_allocation_feedback" default="true"/>
  <arg name="strategy" default="prioritized"/>
  <arg name="motor_input" default="throttle"/>
  <!-- Closed-loop motor speed control (lecture 11 section 5), following the motor model's response
       to the command; open_loop: sigma = (omega - omega_b) / C_R (hexa_allocation/README.md). -->
  <arg name="motor_control" default="pid"/>
  <arg name="ideal_motors" default="false"/>
  <arg name="rotor_acceleration_torque" default="true"/>
  <arg name="apply_rotor_faults" default="true"/>
  <!-- time -->
  <arg name="real_time_factor" default="1.0"/>
  <arg name="lockstep" default="true"/>
  <arg name="lockstep_timeout" default=""/>
  <arg name="rate" default="1000"/>
  <arg name="one_manager" default="true"/>
  <arg name="manager_threads" default="1"/>
  <!-- tools -->
  <arg name="rviz" default="false"/>
  <arg name="markers" default="$(arg rviz)"/>
  <arg name="marker_rate" default="30"/>
  <arg name="record" default="false"/>
  <arg name="bag" default="$(optenv PWD /tmp)/$(arg ns).bag"/>
  <arg name="scenario" default="hover"/>
  <arg name="shutdown_after" default="false"/>
  <!-- Lockstep: the plant stops at the scenario's last step (default with shutdown_after). -->
  <arg name="hold_at_end" default="$(arg shutdown_after)"/>
  <arg name="status" default="true"/>
  <arg name="status_period" default="2.0"/>

  <!-- The plant publishes /clock; every node computes with sim time. -->
  <param name="/use_sim_time" value="true"/>

  <include file="$(find hexa_bringup)/launch/vehicle.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="airframe" value="$(arg airframe)"/>
    <arg name="plant_airframe" value="$(arg plant_airframe)"/>
    <arg name="x" value="$(arg x)"/>
    <arg name="y" value="$(arg y)"/>
    <arg name="z" value="$(arg z)"/>
    <arg name="yaw" value="$(arg yaw)"/>
    <arg name="roll" value="$(arg roll)"/>
    <arg name="pitch" value="$(arg pitch)"/>
    <arg name="p" value="$(arg p)"/>
    <arg name="q" value="$(arg q)"/>
    <arg name="r" value="$(arg r)"/>
    <arg name="settings" value="$(arg settings)"/>
    <arg name="environment" value="$(arg environment)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="controller" value="$(arg controller)"/>
    <arg name="altitude" value="$(arg altitude)"/>
    <arg name="use_allocation_feedback" value="$(arg use_allocation_feedback)"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="motor_input" value="$(arg motor_input)"/>
    <arg name="motor_control" value="$(arg motor_control)"/>
    <arg name="ideal_motors" value="$(arg ideal_motors)"/>
    <arg name="rotor_acceleration_torque" value="$(arg rotor_acceleration_torque)"/>
    <arg name="apply_rotor_faults" value="$(arg apply_rotor_faults)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="lockstep_timeout" value="$(arg lockstep_timeout)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="one_manager" value="$(arg one_manager)"/>
    <arg name="manager_threads" value="$(arg manager_threads)"/>
    <arg name="tf_prefix" value=""/>
    <arg name="publish_clock" value="true"/>
    <arg name="markers" value="$(arg markers)"/>
    <arg name="marker_rate" value="$(arg marker_rate)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="bag" value="$(arg bag)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="shutdown_after" value="$(arg shutdown_after)"/>
    <arg name="hold_at_end" value="$(arg hold_at_end)"/>
    <arg name="status" value="$(arg status)"/>
    <arg name="status_period" value="$(arg status_period)"/>
  </include>

  <!-- rviz in the vehicle's namespace: the display config's topics are relative. -->
  <include if="$(arg rviz)" file="$(find hexa_rviz)/launch/rviz.launch">
    <arg name="ns" value="$(arg ns)"/>
  </include>
</launch>
