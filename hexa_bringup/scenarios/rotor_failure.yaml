description: >
  Hover in attitude mode, then rotor 1 (right) fails completely at 2 s. The allocation drops
  the yaw axis if it cannot hold it with five rotors; altitude, roll and pitch must hold.
mode: attitude
duration: 10.0
events:
  - {time: 2.0, topic: rotor_fault, rotor: 1, efficiency: 0.0}
