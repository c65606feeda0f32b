# The inner loop the golden bags (data/golden) were recorded with, before issue 10 changed its
# defaults: rate gains K_p 37.5 / 37.5 / 25 (PID: 11.145 / 10.954 / 14.5575 N m s/rad), no
# rotor-dynamics term, open-loop motors (the last
# one is a launch argument: motor_control:=open_loop), and before issue 13 made the thrust
# feed-forward use the hover-thrust estimator's mass (hover_thrust_estimator: false in every
# stage: the model mass, as recorded). The golden tests pin these.
rate: {K_p_roll: 37.5, K_p_pitch: 37.5, K_p_yaw: 25.0, rotor_dynamics: false,
       pid_K_p_roll: 11.145, pid_K_p_pitch: 10.954, pid_K_p_yaw: 14.5575,
       hover_thrust_estimator: false}
attitude: {hover_thrust_estimator: false}
position: {hover_thrust_estimator: false}
