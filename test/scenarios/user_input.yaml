description: >
  Replay check (hexa_test replay_scenario.test user_input:=true): nothing scheduled; the test
  publishes a setpoint and a rotor fault itself during the run, as a user's rostopic pub would.
mode: any
duration: 1.5
events: []
