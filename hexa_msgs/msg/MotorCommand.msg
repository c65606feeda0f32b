# Throttle command per motor, paper numbering (index 0 = rotor 1).
Header header
uint64 step                          # step of the state this command answers (lockstep key)
float64[] throttle                   # dimensionless, in [0, 1]
bool[4] allocation_saturated         # AllocationStatus.axis_saturated of this step, passed on to the plant, which echoes it in the next state
