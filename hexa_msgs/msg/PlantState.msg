# State of the simulated vehicle after `step` integration steps: the truth, or on `state` with a
# sensor model on (hexa_model README "Environment"), what the sensors measured of it.
# Frames (REP-103): world = ENU (z up), body = FLU (x forward, y left, z up).
# header.stamp is simulated time; header.frame_id is the world frame ("world").
Header header
uint64 step                             # integration step index k (0 = initial state)
geometry_msgs/Point position            # m, world frame, body origin (centre of mass)
geometry_msgs/Vector3 velocity          # m/s, world frame
geometry_msgs/Vector3 velocity_body     # m/s, body frame (U, V, W of the paper)
geometry_msgs/Vector3 acceleration      # m/s^2, world frame, total (including gravity) at this state
geometry_msgs/Quaternion orientation    # body -> world rotation (unit quaternion)
geometry_msgs/Vector3 euler             # rad, ZYX Euler angles: x = roll phi, y = pitch theta, z = yaw psi (in (-pi, pi])
geometry_msgs/Vector3 angular_velocity  # rad/s, body frame (P, Q, R)
float64[] rotor_speeds                  # rad/s, actual rotor speeds (always >= 0), paper rotor numbering (index 0 = rotor 1)
float64[] throttle                      # [0, 1], throttle currently applied to each motor (empty when motors are bypassed)
bool on_ground                          # true while the ground contact at z = 0 holds the vehicle
bool[4] allocation_saturated            # AllocationStatus.axis_saturated (AXIS_* indices) carried by the command this state was integrated with (step - 1; all false at step 0): the rate stage's saturation feedback, on the lockstep path
