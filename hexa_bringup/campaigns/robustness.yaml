# Robustness campaign of issue 13 (item 5): every controller against plants whose mass and
# inertia are off by up to +-30 % and whose motor time constant T_m is off by up to +-50 % from
# the airframe the controllers are tuned for, in a mean wind of 0, 4 or 8 m/s with Dryden
# turbulence (W20 = the mean), with no rotor failure or rotor 1 dead at 3 s, on two scenarios:
# the paper's Fig. 10 (attitude mode: 5 deg steps, then a 3 m altitude step) and the waypoints
# (position mode, where wind shows: it pushes the vehicle, the drag model has no moment).
#   rosrun hexa_bringup campaign $(rospack find hexa_bringup)/campaigns/robustness.yaml
#   rosrun hexa_bringup campaign report robustness_results
# Its report: hexa_bringup/campaigns/README.md.
description: >
  Issue 13 robustness envelope: DI (with the paper's adaptive vector, without it, with the
  L1-style adaptation), PID and INDI against mass and inertia +-30 %, T_m +-50 %, wind 0-8 m/s
  with turbulence, with and without a rotor failure (Fig. 10 and waypoints).
seed: 13
scenarios: [paper_fig10, waypoints]
airframes: [hexa_x_paper]
controllers: [di, di_noadapt, di_l1, pid, indi]
parameters:
  mass_scale: {values: [0.7, 1.0, 1.3]}
  inertia_scale: {values: [0.7, 1.0, 1.3]}
  motor_time_constant_scale: {values: [0.5, 1.0, 1.5]}
  wind_speed: {values: [0.0, 4.0, 8.0]}   # m/s, mean
  wind_direction_deg: 30.0                # blowing towards 30 deg from +x
  wind_turbulence: 1.0                    # Dryden W20 = the mean wind speed
  fault_rotor: {values: [0, 1]}           # 0: no failure
  fault_time: 3.0                         # s
  fault_efficiency: 0.0                   # the rotor is dead
success:                                  # defaults of README "Campaigns", written out
  final_window: 1.0
  final_attitude_error_deg: 2.0
  final_yaw_error_deg: 10.0
  final_altitude_error: 0.25
  final_position_error: 0.25
  max_tilt_deg: 60.0
  ground_contact: false
