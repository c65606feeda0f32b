# '+' hexacopter of Quan Quan's lecture 11 (section 4, M6): rotor 1 at the nose, then every 60 deg
# clockwise seen from above; odd rotors spin counter-clockwise (delta = +1 in the lecture's
# FRD yaw row), even rotors clockwise. The lecture gives no masses or coefficients: the values
# below are a plausible 1.5 kg hexacopter, documented in README.md next to this file.
name: hexa_plus_lecture
mass: 1.5                   # kg
gravity: 9.81               # m/s^2
inertia:                    # kg m^2, body FLU
  xx: 0.0211
  yy: 0.0219
  zz: 0.0366
  xy: 0.0
  xz: 0.0
  yz: 0.0
rotor_inertia: 2.0e-5       # kg m^2
thrust_coefficient: 1.105e-5   # N/(rad/s)^2
torque_coefficient: 1.779e-7   # N m/(rad/s)^2
linear_drag: [0.1, 0.1, 0.15]        # N/(m/s)
angular_drag: [0.003, 0.003, 0.005]  # N m/(rad/s)
rotors:                     # angle: deg from the nose towards the left (FLU) = -(lecture's clockwise azimuth)
  - {angle: 0.0,    arm: 0.275, spin: ccw}   # 1 front
  - {angle: -60.0,  arm: 0.275, spin: cw}    # 2 front-right
  - {angle: -120.0, arm: 0.275, spin: ccw}   # 3 rear-right
  - {angle: 180.0,  arm: 0.275, spin: cw}    # 4 rear
  - {angle: 120.0,  arm: 0.275, spin: ccw}   # 5 rear-left
  - {angle: 60.0,   arm: 0.275, spin: cw}    # 6 front-left
motor:
  time_constant: 0.0136     # s
  gain: 1148.0              # rad/s per unit throttle
  bias: 0.0                 # rad/s
  speed_min: 50.0           # rad/s
  speed_max: 1148.0         # rad/s (hover 471 rad/s)
