# A flat-output trajectory for the position stage (topic `flat_trajectory`), with the jerk and
# snap trajectory_msgs/MultiDOFJointTrajectory cannot carry. Sampled at every plant step from the
# state's stamp. Refused (counted in position_status.rejected_setpoints, the reference in force
# held): no point, a non-finite field, time_from_start not strictly increasing, frame_id other
# than `world` (or empty), an unknown mode, a point beyond the stage's position limits, an append
# that does not start after the trajectory in force, a first point more than 0.05 s before the
# step it is used at. After the last point the stage holds its position and yaw at rest.
uint8 REPLACE = 0   # the trajectory replaces the reference from the step it is used at
uint8 APPEND = 1    # it continues the trajectory in force (must start after its last point)

Header header       # stamp = sim time of time_from_start 0 (0: the step it is used at); frame_id world
uint8 mode          # REPLACE or APPEND
FlatPoint[] points
