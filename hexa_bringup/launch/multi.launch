<?xml version="1.0"?>
<!-- Two vehicles side by side, each with its own namespace, nodelet manager, control chain,
     tf prefix and scenario. Only the first plant publishes /clock (publish_clock): there is one
     ROS clock. Each plant keeps its own lockstep with its own chain and is paced to wall time,
     so the sim times of the two vehicles agree only as well as both keep real time (see
     "Several vehicles" in hexa_bringup/README.md); real_time_factor 0 is refused here because
     the second vehicle would then run on a clock that is not its own.
       roslaunch hexa_bringup multi.launch
       roslaunch hexa_bringup multi.launch scenario2:=rotor_failure controller2:=pid -->
<launch>
  <arg name="ns1" default="hexa1"/>
  <arg name="ns2" default="hexa2"/>
  <arg name="airframe1" default="hexa_x_paper"/>
  <arg name="airframe2" default="hexa_x_paper"/>
  <arg name="mode1" default="attitude"/>
  <arg name="mode2" default="attitude"/>
  <arg name="controller1" default="di"/>
  <arg name="controller2" default="di"/>
  <arg name="scenario1" default="hover"/>
  <arg name="scenario2" default="hover"/>
  <arg name="x1" default="0.0"/>
  <arg name="y1" default="0.0"/>
  <arg name="z1" default="1.0"/>
  <arg name="x2" default="2.0"/>
  <arg name="y2" default="0.0"/>
  <arg name="z2" default="1.0"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="_rtf" value="$(eval real_time_factor if float(real_time_factor) &gt; 0 else arg('multi.launch needs real_time_factor &gt; 0: only the first plant publishes /clock'))"/>
  <arg name="rate" default="1000"/>
  <arg name="one_manager" default="true"/>
  <arg name="rviz" default="false"/>
  <arg name="record" default="false"/>
  <arg name="status" default="true"/>

  <param name="/use_sim_time" value="true"/>

  <include file="$(find hexa_bringup)/launch/vehicle.launch">
    <arg name="ns" value="$(arg ns1)"/>
    <arg name="tf_prefix" value="$(arg ns1)/"/>
    <arg name="publish_clock" value="true"/>
    <arg name="airframe" value="$(arg airframe1)"/>
    <arg name="mode" value="$(arg mode1)"/>
    <arg name="controller" value="$(arg controller1)"/>
    <arg name="scenario" value="$(arg scenario1)"/>
    <arg name="x" value="$(arg x1)"/>
    <arg name="y" value="$(arg y1)"/>
    <arg name="z" value="$(arg z1)"/>
    <arg name="real_time_factor" value="$(arg _rtf)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="one_manager" value="$(arg one_manager)"/>
    <arg name="markers" value="$(arg rviz)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="status" value="$(arg status)"/>
  </include>

  <include file="$(find hexa_bringup)/launch/vehicle.launch">
    <arg name="ns" value="$(arg ns2)"/>
    <arg name="tf_prefix" value="$(arg ns2)/"/>
    <arg name="publish_clock" value="false"/>
    <arg name="airframe" value="$(arg airframe2)"/>
    <arg name="mode" value="$(arg mode2)"/>
    <arg name="controller" value="$(arg controller2)"/>
    <arg name="scenario" value="$(arg scenario2)"/>
    <arg name="x" value="$(arg x2)"/>
    <arg name="y" value="$(arg y2)"/>
    <arg name="z" value="$(arg z2)"/>
    <arg name="real_time_factor" value="$(arg _rtf)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="one_manager" value="$(arg one_manager)"/>
    <arg name="markers" value="$(arg rviz)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="status" value="$(arg status)"/>
  </include>

  <!-- rviz in the vehicle's namespace: the display config's topics are relative. -->
  <include if="$(arg rviz)" file="$(find hexa_rviz)/launch/rviz.launch">
    <arg name="ns" value="$(arg ns1)"/>
  </include>
</launch>
