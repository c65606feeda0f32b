description: >
  Position mode: minimum-snap polynomials through 6 waypoints (at rest at both ends), time
  allocated for at most 4 m/s and 3 m/s^2, as one flat_trajectory message.
mode: position
duration: 20.0
events:
  - time: 1.0
    topic: flat_trajectory
    trajectory:
      type: minimum_snap
      waypoints: [[0, 0, 1], [6, 0, 2], [9, 5, 2.5], [4, 9, 2], [-3, 6, 1.5], [0, 0, 1]]
      max_speed: 4.0
      max_acceleration: 3.0
