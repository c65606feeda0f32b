# One point of a flat-output trajectory (world ENU, REP-103; SI units). Between two points the
# position stage interpolates each axis with the polynomial that matches position, velocity,
# acceleration, jerk and snap at both points, and yaw with the one matching yaw, yaw rate and yaw
# acceleration (hexa_control/flat_trajectory.h). Give 0 for derivatives you do not know.
duration time_from_start                  # s after the trajectory's header stamp; strictly increasing
geometry_msgs/Vector3 position            # m, world
geometry_msgs/Vector3 velocity            # m/s, world
geometry_msgs/Vector3 acceleration        # m/s^2, world (feeds thrust and attitude)
geometry_msgs/Vector3 jerk                # m/s^3, world (feeds the Euler-rate feed-forward)
geometry_msgs/Vector3 snap                # m/s^4, world (shapes the interpolation only)
float64 yaw                               # rad, ZYX yaw (wrapped; interpolated the short way)
float64 yaw_rate                          # rad/s, d(yaw)/dt (feeds the yaw-rate feed-forward)
float64 yaw_acceleration                  # rad/s^2 (shapes the yaw interpolation only)
