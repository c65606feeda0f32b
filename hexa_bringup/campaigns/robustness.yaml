# Robustness campaign of issue 13 (item 5): every controller against plants whose mass, inertia
# and motor time constant T_m are off by up to +-30 % from the airframe the controllers are
# tuned for, with no rotor failure or rotor 1 dead at 3 s, on the paper's Fig. 10 scenario
# (attitude steps of 5 deg, then an altitude step of 3 m).
#   rosrun hexa_bringup campaign $(rospack find hexa_bringup)/campaigns/robustness.yaml
#   rosrun hexa_bringup campaign report robustness_results
# Its report: hexa_bringup/campaigns/README.md.
#
# NOT YET: the issue also asks for wind 0-8 m/s. The wind model (issue 13 item 1) does not exist
# in the simulation; `wind_speed` is refused until it does. Add it here then, e.g.
#   wind_speed: {values: [0.0, 4.0, 8.0]}
description: >
  Issue 13 robustness envelope: DI, DI without the adaptive vector and PID against mass,
  inertia and T_m +-30 %, with and without a rotor failure (paper Fig. 10 scenario).
seed: 13
scenarios: [paper_fig10]
airframes: [hexa_x_paper]
controllers: [di, di_noadapt, pid]
parameters:
  mass_scale: {values: [0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3]}
  inertia_scale: {values: [0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3]}
  motor_time_constant_scale: {values: [0.7, 0.85, 1.0, 1.15, 1.3]}
  fault_rotor: {values: [0, 1]}       # 0: no failure
  fault_time: 3.0                     # s: after the attitude steps, during the altitude step
  fault_efficiency: 0.0               # the rotor is dead
success:                              # defaults of README "Campaigns", written out
  final_window: 1.0
  final_attitude_error_deg: 2.0
  final_yaw_error_deg: 10.0
  final_altitude_error: 0.25
  max_tilt_deg: 60.0
  ground_contact: false
