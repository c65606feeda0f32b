# Status of the attitude or rate controller at one step.
Header header
uint64 step                              # step of the state this status belongs to
string controller                        # "di" (dynamic inversion) or "pid" (lecture Euler cascade)
string stage                             # "attitude" or "rate"
geometry_msgs/Vector3 attitude_error     # rad, commanded - measured Euler angles (yaw wrapped), attitude stage
geometry_msgs/Vector3 rate_command       # rad/s, body rate command in force
geometry_msgs/Vector3 rate_error         # rad/s, commanded - measured body rates (e2 of the paper)
geometry_msgs/Vector3 v_pd               # rad/s^2, PD part of the pseudo-control (eq. 19)
geometry_msgs/Vector3 v_ad               # rad/s^2, adaptive vector (eq. 22, sign convention in the README)
bool[3] adaptation_frozen                # per axis: adaptation held because the allocation saturated it or the state is stale
float64 altitude_error                   # m, commanded - measured z (0 when thrust is direct)
float64 thrust                           # N, thrust demand in force
uint64 rejected_setpoints                # cumulative count of refused setpoints (NaN/Inf/absurd)
uint64 stale_states                      # cumulative count of inputs not used: stale, repeated, out-of-order or jumping states, and streamed setpoints dropped by the step pairing
uint64 late_setpoints                    # cumulative count of setpoints first used at a step after their (non-zero) stamp
float64 hover_mass                       # kg, the hover-thrust estimator's effective mass m_eff (the model mass until it has learnt; hexa_control README "Hover-thrust estimator")
bool hover_thrust_active                 # this step's thrust feed-forward used hover_mass (hover_thrust_estimator on and this stage's thrust loop in force)
uint64 hover_thrust_refused              # cumulative count of the estimator's samples refused by its innovation gate or non-finite
