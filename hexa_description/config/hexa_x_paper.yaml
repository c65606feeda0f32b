# X-type hexacopter of Zhao, Wang & Dong (2016), Table 1, in the paper's rotor numbering
# (= PX4 Hexa-X). Values marked [Table 1] are the paper's; every other value is ours, chosen
# to be plausible for this vehicle and documented in README.md next to this file.
name: hexa_x_paper
mass: 6.08                  # kg [Table 1]
gravity: 9.81               # m/s^2
inertia:                    # kg m^2, body FLU [Table 1: diagonal only]
  xx: 0.2972
  yy: 0.2921
  zz: 0.5823
  xy: 0.0
  xz: 0.0
  yz: 0.0
rotor_inertia: 7.84e-5      # kg m^2, I_r [Table 1]
thrust_coefficient: 6.9e-7  # N/(rad/s)^2, c_T [Table 1]
torque_coefficient: 1.38e-8 # N m/(rad/s)^2, c_Q [Table 1 prints the unit as N/(rad/s)^2]
linear_drag: [0.25, 0.25, 0.35]     # N/(m/s), k_U k_V k_W (not in the paper)
angular_drag: [0.012, 0.012, 0.018] # N m/(rad/s), t_P t_Q t_R (not in the paper)
rotors:                     # angle: deg from the nose towards the left (FLU); arm: m; spin seen from above
  - {angle: -90.0,  arm: 0.5, spin: cw}    # 1 right         [L = 500 mm, Table 1]
  - {angle: 90.0,   arm: 0.5, spin: ccw}   # 2 left
  - {angle: 30.0,   arm: 0.5, spin: cw}    # 3 front-left
  - {angle: -150.0, arm: 0.5, spin: ccw}   # 4 rear-right
  - {angle: -30.0,  arm: 0.5, spin: ccw}   # 5 front-right
  - {angle: 150.0,  arm: 0.5, spin: cw}    # 6 rear-left
motor:                      # lecture section 5 model (not in the paper)
  time_constant: 0.02       # s, T_m
  gain: 5900.0              # rad/s per unit throttle, C_R
  bias: 100.0               # rad/s, omega_b
  speed_min: 200.0          # rad/s
  speed_max: 6000.0         # rad/s (hover is 3795 rad/s: thrust-to-weight 2.5)
