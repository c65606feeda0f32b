# Rotor speeds, paper numbering (index 0 = rotor 1). Always >= 0; spin direction is airframe data.
Header header
uint64 step                          # step of the state this command answers
float64[] speeds                     # rad/s
# As commands from the allocation (rotor_speed_cmd), the lockstep chain's fields (empty or false otherwise):
bool[4] allocation_saturated         # AllocationStatus.axis_saturated of this step (AXIS_* indices), passed on to the motor command and the plant
PlantState state                     # the state this command answers, passed on from torque_thrust: what the motor controller reads
