# Body-rate command for the rate (inner-loop) controller.
# The thrust comes either directly from `thrust` or from the altitude loop holding `altitude`.
uint8 THRUST_FROM_ALTITUDE = 0
uint8 THRUST_DIRECT = 1

Header header
uint64 step                          # step of the state this setpoint answers (0 when published by a user)
geometry_msgs/Vector3 body_rate      # rad/s, desired body rates P, Q, R (body FLU)
uint8 thrust_mode                    # THRUST_FROM_ALTITUDE (default: the altitude loop holds `altitude`) or THRUST_DIRECT
float64 thrust                       # N, total thrust along body z (THRUST_DIRECT)
float64 altitude                     # m, desired z in world ENU (THRUST_FROM_ALTITUDE)
PlantState state                     # streamed (from the attitude stage): the state this setpoint answers, which the rate stage computes with (no pairing with `state`); empty from a user
