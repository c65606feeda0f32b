description: >
  (hexa_bringup test_metrics.py: the streamed circle that scenarios/circle.yaml was before it
  became one flat_trajectory message.)
  Example for position mode: fly to the start of a 1 m circle at 2 m, then one turn of it in
  10 s (setpoints streamed at 50 Hz), then hold the last point.
mode: position
duration: 20.0
events:
  - {time: 1.0, topic: position_setpoint, x: 1.0, y: 0.0, z: 2.0}
  - time: 5.0
    topic: position_setpoint
    circle: {center: [0.0, 0.0, 2.0], radius: 1.0, period: 10.0, turns: 1, rate: 50}
