<?xml version="1.0"?>
<!-- One simulated vehicle in namespace `ns`: plant, control chain for the chosen mode, and the
     optional markers, recorder, scenario player and status line. Included by sim.launch (one
     vehicle) and multi.launch (several); every argument is documented in hexa_bringup/README.md.
     With one_manager:=true every nodelet is loaded into <ns>/manager; with false each stage is a
     `nodelet standalone` process of the same name: same graph, same topics, same parameters. -->
<launch>
  <arg name="ns" default="hexa"/>
  <arg name="airframe" default="hexa_x_paper"/>
  <arg name="plant_airframe" default="$(arg airframe)"/>
  <!-- An airframe is a name in config/ or an absolute path of a YAML file. -->
  <arg name="vehicle_file" default="$(eval airframe if str(airframe).startswith('/') else find('hexa_description') + '/config/' + str(airframe) + '.yaml')"/>
  <arg name="plant_vehicle_file" default="$(eval plant_airframe if str(plant_airframe).startswith('/') else find('hexa_description') + '/config/' + str(plant_airframe) + '.yaml')"/>
  <arg name="mode" default="attitude"/>
  <arg name="controller" default="di"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="lockstep" default="true"/>
  <arg name="lockstep_timeout" default=""/>
  <arg name="rate" default="1000"/>
  <arg name="one_manager" default="true"/>
  <!-- Worker threads of the manager: 1 hands each callback to the one worker without the
       contention of two (benchmark_graph: 97 % of the bare relays against 86 % with nodelet's
       default of one per core on this 2-core machine). The lockstep chain is sequential, so
       nothing is lost. Per stage (one_manager:=false) the thread count changed nothing. -->
  <arg name="manager_threads" default="1"/>
  <arg name="motor_input" default="throttle"/>
  <!-- Closed-loop motor speed control (lecture 11 section 5), following the motor model's response
       to the command; open_loop: sigma = (omega - omega_b) / C_R (hexa_allocation/README.md). -->
  <arg name="motor_control" default="pid"/>
  <arg name="strategy" default="prioritized"/>
  <arg name="use_allocation_feedback" default="true"/>
  <arg name="ideal_motors" default="false"/>
  <arg name="rotor_acceleration_torque" default="true"/>
  <arg name="apply_rotor_faults" default="true"/>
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
  <arg name="environment" default=""/>
  <arg name="environment_file" default="$(eval '' if environment == '' else environment if str(environment).startswith('/') else find('hexa_bringup') + '/environments/' + str(environment) + '.yaml')"/>
  <arg name="altitude" default=""/>
  <arg name="tf_prefix" default=""/>
  <arg name="publish_clock" default="true"/>
  <!-- Hz of wall time, at most (0: a /clock per step); the plant's README says why. -->
  <arg name="clock_rate" default="100"/>
  <arg name="markers" default="false"/>
  <arg name="marker_rate" default="30"/>
  <arg name="record" default="false"/>
  <arg name="bag" default="$(optenv PWD /tmp)/$(arg ns).bag"/>
  <arg name="scenario" default="hover"/>
  <arg name="shutdown_after" default="false"/>
  <arg name="hold_at_end" default="$(arg shutdown_after)"/>
  <arg name="status" default="true"/>
  <arg name="status_period" default="2.0"/>
  <!-- plant:=false player:=false record:=false status:=false: the stages alone, configured as
       with everything (what replay.launch feeds a recorded run into). -->
  <arg name="plant" default="true"/>
  <arg name="player" default="true"/>

  <!-- Refuse misspelt choices here, before anything starts (the message names the argument). -->
  <arg name="_mode" value="$(eval mode if mode in ('rate', 'attitude', 'position') else arg('mode must be rate, attitude or position, not ' + str(mode)))"/>
  <arg name="_controller" value="$(eval controller if controller in ('di', 'pid', 'indi') else arg('controller must be di, pid or indi, not ' + str(controller)))"/>
  <!-- indi is a rate law: the DI attitude loop flies above it (hexa_control registry.h). -->
  <arg name="_attitude_controller" value="$(eval 'di' if controller == 'indi' else controller)"/>
  <arg name="_motor_input" value="$(eval motor_input if motor_input in ('throttle', 'rotor_speed') else arg('motor_input must be throttle or rotor_speed, not ' + str(motor_input)))"/>

  <arg name="_cmd" value="$(eval 'load' if one_manager else 'standalone')"/>
  <!-- No bond: on a loaded machine a manager busy with a free-running lockstep can miss the
       bond heartbeats for seconds, and a broken bond unloads the nodelet mid-run. The manager is
       required (its death ends the launch) and a failed load still exits the loader with an
       error (required), so nothing is lost by it. -->
  <arg name="_manager" value="$(eval 'manager --no-bond' if one_manager else '')"/>
  <!-- With one_manager, every `nodelet load` is a process that only waits; as a sim-time node it
       would receive /clock over TCP at every step (at real_time_factor 0, 5-10 % of a core per
       loader in `top`; on an idle 2-core machine benchmark_graph shows no steps/s difference,
       under load it competes with the graph). Its /clock is remapped away; the nodelets in the
       manager keep the manager's /clock (the plant advertises /clock without remappings).
       Standalone stages (one_manager:=false) need /clock and keep it. -->

  <group ns="$(arg ns)">
    <!-- Loaded into the namespace, so `rate: {adaptive: false}` is /<ns>/rate/adaptive: the
         stage's private parameter that its dynamic_reconfigure server starts from. -->
    <rosparam if="$(eval settings != '')" command="load" file="$(arg settings)"/>
    <node if="$(arg one_manager)" pkg="nodelet" type="nodelet" name="manager" args="manager"
          output="screen" required="true">
      <param name="num_worker_threads" value="$(arg manager_threads)"/>
    </node>

    <node if="$(eval mode == 'position')" pkg="nodelet" type="nodelet" name="position"
          output="screen" required="true" args="$(arg _cmd) hexa_control/Position $(arg _manager)">
      <remap if="$(arg one_manager)" from="/clock" to="clock_not_used"/>
      <param name="vehicle_file" value="$(arg vehicle_file)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param name="tf_prefix" value="$(arg tf_prefix)"/>
    </node>

    <node if="$(eval mode != 'rate')" pkg="nodelet" type="nodelet" name="attitude"
          output="screen" required="true" args="$(arg _cmd) hexa_control/Attitude $(arg _manager)">
      <remap if="$(arg one_manager)" from="/clock" to="clock_not_used"/>
      <param name="vehicle_file" value="$(arg vehicle_file)"/>
      <param name="controller" value="$(arg _attitude_controller)"/>
      <param name="setpoint_stream" value="$(eval mode == 'position')"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param name="tf_prefix" value="$(arg tf_prefix)"/>
      <param if="$(eval mode == 'attitude' and altitude != '')" name="initial_altitude" value="$(arg altitude)"/>
    </node>

    <node pkg="nodelet" type="nodelet" name="rate" output="screen" required="true"
          args="$(arg _cmd) hexa_control/Rate $(arg _manager)">
      <remap if="$(arg one_manager)" from="/clock" to="clock_not_used"/>
      <param name="vehicle_file" value="$(arg vehicle_file)"/>
      <param name="controller" value="$(arg _controller)"/>
      <param name="setpoint_stream" value="$(eval mode != 'rate')"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param name="use_allocation_feedback" value="$(arg use_allocation_feedback)"/>
      <param name="tf_prefix" value="$(arg tf_prefix)"/>
      <param if="$(eval mode == 'rate' and altitude != '')" name="initial_altitude" value="$(arg altitude)"/>
    </node>

    <node pkg="nodelet" type="nodelet" name="allocation" output="screen" required="true"
          args="$(arg _cmd) hexa_allocation/Allocation $(arg _manager)">
      <remap if="$(arg one_manager)" from="/clock" to="clock_not_used"/>
      <param name="vehicle_file" value="$(arg vehicle_file)"/>
      <param name="strategy" value="$(arg strategy)"/>
    </node>

    <!-- motor_input:=rotor_speed bypasses the motor controller: the plant takes rotor_speed_cmd. -->
    <node if="$(eval motor_input == 'throttle')" pkg="nodelet" type="nodelet" name="motor_controller"
          output="screen" required="true"
          args="$(arg _cmd) hexa_allocation/MotorController $(arg _manager)">
      <remap if="$(arg one_manager)" from="/clock" to="clock_not_used"/>
      <param name="vehicle_file" value="$(arg vehicle_file)"/>
      <param name="mode" value="$(arg motor_control)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
    </node>

    <node if="$(arg markers)" pkg="nodelet" type="nodelet" name="markers" output="screen"
          required="true" args="$(arg _cmd) hexa_rviz/Markers $(arg _manager)">
      <remap if="$(arg one_manager)" from="/clock" to="clock_not_used"/>
      <param name="vehicle_file" value="$(arg vehicle_file)"/>
      <param name="rate" value="$(arg marker_rate)"/>
    </node>

    <node if="$(arg record)" pkg="nodelet" type="nodelet" name="recorder" output="screen"
          required="true" args="$(arg _cmd) hexa_bringup/Recorder $(arg _manager)">
      <remap if="$(arg one_manager)" from="/clock" to="clock_not_used"/>
      <param name="bag" value="$(arg bag)"/>
    </node>

    <!-- The plant comes last: its first state should find the chain subscribed (a stage that
         computed a step whose output nobody received yet would otherwise wait for a republish). -->
    <node if="$(arg plant)" pkg="nodelet" type="nodelet" name="plant" output="screen" required="true"
          args="$(arg _cmd) hexa_model/Plant $(arg _manager)">
      <remap if="$(arg one_manager)" from="/clock" to="clock_not_used"/>
      <param name="vehicle_file" value="$(arg plant_vehicle_file)"/>
      <param name="rate" value="$(arg rate)"/>
      <param name="real_time_factor" value="$(arg real_time_factor)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param if="$(eval lockstep_timeout != '')" name="lockstep_timeout" value="$(arg lockstep_timeout)"/>
      <param name="motor_input" value="$(arg _motor_input)"/>
      <rosparam param="initial_position" subst_value="true">[$(arg x), $(arg y), $(arg z)]</rosparam>
      <param name="initial_yaw" value="$(arg yaw)"/>
      <param name="initial_roll" value="$(arg roll)"/>
      <param name="initial_pitch" value="$(arg pitch)"/>
      <rosparam param="initial_angular_velocity" subst_value="true">[$(arg p), $(arg q), $(arg r)]</rosparam>
      <param name="tf_prefix" value="$(arg tf_prefix)"/>
      <param name="ideal_motors" value="$(arg ideal_motors)"/>
      <param name="rotor_acceleration_torque" value="$(arg rotor_acceleration_torque)"/>
      <param name="apply_rotor_faults" value="$(arg apply_rotor_faults)"/>
      <param name="publish_clock" value="$(arg publish_clock)"/>
      <param name="clock_rate" value="$(arg clock_rate)"/>
      <param name="environment_file" value="$(arg environment_file)"/>
      <!-- In lockstep the scenario player is part of it: the plant steps as far as it clears. -->
      <param name="wait_for_clearance" value="$(arg lockstep)"/>
    </node>

    <!-- required only when it is meant to end the launch (scenario over). -->
    <node if="$(arg player)" pkg="hexa_bringup" type="scenario_player" name="scenario_player" output="screen"
          required="$(arg shutdown_after)">
      <param name="scenario" value="$(arg scenario)"/>
      <param name="mode" value="$(arg _mode)"/>
      <param name="vehicle_file" value="$(arg vehicle_file)"/>
      <param name="tf_prefix" value="$(arg tf_prefix)"/>
      <param name="shutdown_after" value="$(arg shutdown_after)"/>
      <param name="hold_at_end" value="$(arg hold_at_end)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param name="rate" value="$(arg rate)"/>
      <!-- Written into the recording (scenario_info): how to fly this run again. -->
      <rosparam param="launch_args" subst_value="true">
        {airframe: "$(arg vehicle_file)", plant_airframe: "$(arg plant_vehicle_file)", mode: "$(arg _mode)",
         controller: "$(arg _controller)", motor_control: "$(arg motor_control)", strategy: "$(arg strategy)",
         motor_input: "$(arg _motor_input)", use_allocation_feedback: "$(arg use_allocation_feedback)",
         ideal_motors: "$(arg ideal_motors)", rotor_acceleration_torque: "$(arg rotor_acceleration_torque)",
         apply_rotor_faults: "$(arg apply_rotor_faults)", rate: "$(arg rate)", lockstep: "$(arg lockstep)",
         x: "$(arg x)", y: "$(arg y)", z: "$(arg z)", yaw: "$(arg yaw)", altitude: "$(arg altitude)",
         roll: "$(arg roll)", pitch: "$(arg pitch)", p: "$(arg p)", q: "$(arg q)", r: "$(arg r)",
         settings: "$(arg settings)", environment: "$(arg environment_file)"}
      </rosparam>
      <!-- It times events by its vehicle's state stamps: /clock would only cost CPU. -->
      <remap from="/clock" to="clock_not_used"/>
    </node>

    <node if="$(arg status)" pkg="hexa_bringup" type="status" name="status" output="screen">
      <param name="period" value="$(arg status_period)"/>
      <remap from="/clock" to="clock_not_used"/>
    </node>
  </group>
</launch>
