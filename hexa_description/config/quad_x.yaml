# Quad-X in PX4 numbering (1 front-right CCW, 2 rear-left CCW, 3 front-left CW, 4 rear-right CW),
# a plausible 1.4 kg vehicle: shows that nothing in hexa assumes six rotors.
name: quad_x
mass: 1.4                   # kg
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
rotors:
  - {angle: -45.0,  arm: 0.225, spin: ccw}   # 1 front-right
  - {angle: 135.0,  arm: 0.225, spin: ccw}   # 2 rear-left
  - {angle: 45.0,   arm: 0.225, spin: cw}    # 3 front-left
  - {angle: -135.0, arm: 0.225, spin: cw}    # 4 rear-right
motor:
  time_constant: 0.0136     # s
  gain: 1148.0              # rad/s per unit throttle
  bias: 0.0                 # rad/s
  speed_min: 50.0           # rad/s
  speed_max: 1148.0         # rad/s (hover 560 rad/s)
