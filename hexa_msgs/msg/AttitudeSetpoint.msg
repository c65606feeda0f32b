# Attitude command for the attitude controller (ZYX Euler angles, REP-103).
# Either `altitude` feeds the altitude PID, or `thrust` is used as is (position controller).
uint8 THRUST_FROM_ALTITUDE = 0
uint8 THRUST_DIRECT = 1

Header header
uint64 step                          # step of the state this setpoint answers (0 when published by a user)
float64 roll                         # rad, desired roll phi
float64 pitch                        # rad, desired pitch theta (positive = nose down in FLU)
float64 yaw                          # rad, desired yaw psi (wrapped to (-pi, pi] by the controller)
geometry_msgs/Vector3 euler_rate     # rad/s, optional feed-forward of the Euler-angle rates (phi_dot, theta_dot, psi_dot)
uint8 thrust_mode                    # THRUST_FROM_ALTITUDE or THRUST_DIRECT
float64 altitude                     # m, desired z in world ENU (THRUST_FROM_ALTITUDE)
float64 thrust                       # N, total thrust demand along body z (THRUST_DIRECT)
PlantState state                     # streamed (from the position stage): the state this setpoint answers, which the attitude stage computes with; empty from a user
