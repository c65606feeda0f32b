# Result of one control-allocation step.
uint8 AXIS_THRUST = 0
uint8 AXIS_ROLL = 1
uint8 AXIS_PITCH = 2
uint8 AXIS_YAW = 3

Header header
uint64 step                              # step of the torque_thrust this answers
string strategy                          # allocation strategy in force
geometry_msgs/Vector3 demanded_torque    # N m, body FLU, after input validation
float64 demanded_thrust                  # N
geometry_msgs/Vector3 achieved_torque    # N m, body FLU, B * omega^2 of the commanded speeds (with rotor efficiencies)
float64 achieved_thrust                  # N
bool[4] axis_saturated                   # per axis (AXIS_*): the demand on this axis was not met
bool[4] axis_controllable                # per axis (AXIS_*): the axis can still be influenced with the healthy rotors
bool[] rotor_saturated                   # per rotor: commanded speed is at omega_min or omega_max
float64[] rotor_efficiency               # per rotor, [0, 1] as in force (1 = healthy)
float64 condition_number                 # of the effectiveness matrix restricted to the controllable axes
uint64 rejected_inputs                   # cumulative count of torque_thrust messages replaced by the safe output
uint64 out_of_sequence_demands           # cumulative count of torque_thrust messages whose step was neither the next one nor a repeat of the last (stale, jumping, forged): answered all the same, with their step
