description: >
  hexa_bringup's hover scenario (hold the first state) with an end, so that a run of it can be
  recorded to its last step and replayed (launch_args/replay_scenario.test).
mode: any
duration: 3.0
events: []
