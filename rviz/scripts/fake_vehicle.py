#!/usr/bin/python3
"""Publishes a made-up but physically plausible vehicle for looking at the hexa rviz markers
without a simulation: the paper hexacopter hovering at 2 m after rotor 1 has failed.

It flies a slow circle (radius 0.6 m) at 2 m with a few degrees of roll and pitch and its yaw
let go (it spins slowly, as a hexacopter does after losing a rotor); rotor 1 is failed
(efficiency 0, speed 0), rotor 2 is at its lower speed limit (saturated) to balance the roll
torque, the others carry the weight (sum of c_T omega^2 = m g). Publishes, in its namespace:
state (hexa_msgs/PlantState), odom (nav_msgs/Odometry), allocation_status,
attitude_setpoint and position_setpoint, and the tf world -> <tf_prefix>base_link on /tf, all
stamped with the current ROS time.

Parameters: ~vehicle_file (required), ~rate (Hz, default 100), ~altitude (m, default 2),
~tf_prefix (default "").
"""
import math

import rospy
import yaml
from geometry_msgs.msg import PoseStamped, TransformStamped
from hexa_msgs.msg import AllocationStatus, AttitudeSetpoint, PlantState
from nav_msgs.msg import Odometry


def tf_message_class():
    """tf2_msgs/TFMessage; Debian's python3-tf2-msgs is optional, so without it the class is
    generated from its definition (same MD5, same wire format) as rosbag does for bag types."""
    try:
        from tf2_msgs.msg import TFMessage
        return TFMessage
    except ImportError:
        import genpy.dynamic
        text = ("geometry_msgs/TransformStamped[] transforms\n" + "=" * 80 +
                "\nMSG: geometry_msgs/TransformStamped\n" + TransformStamped._full_text)
        return genpy.dynamic.generate_dynamic("tf2_msgs/TFMessage", text)["tf2_msgs/TFMessage"]


def quaternion_from_euler(roll, pitch, yaw):
    """ZYX Euler angles -> (w, x, y, z) of the body -> world rotation."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


def rotor_speeds(vehicle, t):
    """Speeds (rad/s) after a rotor-1 failure: 1 stopped, 2 at speed_min, 3..6 share m g."""
    n = len(vehicle["rotors"])
    c_t = float(vehicle["thrust_coefficient"])
    weight = float(vehicle["mass"]) * float(vehicle["gravity"])
    w_min = float(vehicle["motor"]["speed_min"])
    speeds = [0.0, w_min] + [0.0] * (n - 2)
    # Rotors 4 and 5 (right side) carry more than 3 and 6 to make up for rotor 1.
    shares = [0.0, 0.0] + [1.0, 1.8, 1.8, 1.0][: n - 2] + [1.0] * max(0, n - 6)
    rest = weight - c_t * w_min ** 2
    for i in range(2, n):
        thrust = rest * shares[i] / sum(shares)
        ripple = 1.0 + 0.01 * math.sin(7.0 * t + i)
        speeds[i] = math.sqrt(thrust / c_t) * ripple
    return speeds


def main():
    rospy.init_node("fake_vehicle")
    path = rospy.get_param("~vehicle_file", "")
    if not path:
        rospy.logfatal("fake_vehicle: ~vehicle_file (absolute path of an airframe YAML) is not set")
        raise SystemExit(1)
    with open(path) as f:
        vehicle = yaml.safe_load(f)
    n = len(vehicle["rotors"])
    rate = float(rospy.get_param("~rate", 100.0))
    altitude = float(rospy.get_param("~altitude", 2.0))
    body_frame = rospy.get_param("~tf_prefix", "") + "base_link"
    TFMessage = tf_message_class()
    tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)

    state_pub = rospy.Publisher("state", PlantState, queue_size=10)
    odom_pub = rospy.Publisher("odom", Odometry, queue_size=10)
    status_pub = rospy.Publisher("allocation_status", AllocationStatus, queue_size=10)
    attitude_pub = rospy.Publisher("attitude_setpoint", AttitudeSetpoint, queue_size=10)
    position_pub = rospy.Publisher("position_setpoint", PoseStamped, queue_size=10)

    radius, period = 0.6, 40.0
    t0 = rospy.get_time()
    step = 0
    r = rospy.Rate(rate)
    while not rospy.is_shutdown():
        now = rospy.Time.now()
        t = now.to_sec() - t0
        a = 2.0 * math.pi * t / period
        roll = math.radians(8.0) + math.radians(1.5) * math.sin(1.3 * t)
        pitch = math.radians(-3.0) + math.radians(1.0) * math.sin(0.9 * t)
        yaw = math.atan2(math.sin(0.25 * t + 0.8), math.cos(0.25 * t + 0.8))
        q = quaternion_from_euler(roll, pitch, yaw)

        s = PlantState()
        s.header.stamp = now
        s.header.frame_id = "world"
        s.step = step
        s.position.x = radius * math.cos(a)
        s.position.y = radius * math.sin(a)
        s.position.z = altitude + 0.05 * math.sin(0.5 * t)
        v = 2.0 * math.pi * radius / period
        s.velocity.x, s.velocity.y = -v * math.sin(a), v * math.cos(a)
        s.orientation.w, s.orientation.x, s.orientation.y, s.orientation.z = q
        s.euler.x, s.euler.y, s.euler.z = roll, pitch, yaw
        s.angular_velocity.z = 0.25
        s.rotor_speeds = rotor_speeds(vehicle, t)
        state_pub.publish(s)

        o = Odometry()
        o.header = s.header
        o.child_frame_id = body_frame
        o.pose.pose.position = s.position
        o.pose.pose.orientation = s.orientation
        o.twist.twist.angular = s.angular_velocity
        odom_pub.publish(o)
        tf = TransformStamped()
        tf.header = s.header
        tf.child_frame_id = body_frame
        tf.transform.translation.x, tf.transform.translation.y = s.position.x, s.position.y
        tf.transform.translation.z = s.position.z
        tf.transform.rotation = s.orientation
        tf_pub.publish(TFMessage(transforms=[tf]))

        st = AllocationStatus()
        st.header.stamp = now
        st.step = step
        st.strategy = "fake"
        st.rotor_saturated = [False, True] + [False] * (n - 2)
        st.rotor_efficiency = [0.0] + [1.0] * (n - 1)
        status_pub.publish(st)

        if step % max(1, int(rate / 10)) == 0:
            sp = AttitudeSetpoint()
            sp.header.stamp = now
            sp.roll, sp.pitch, sp.yaw = math.radians(14.0), math.radians(-6.0), 0.0  # yaw let go
            sp.thrust_mode = AttitudeSetpoint.THRUST_FROM_ALTITUDE
            sp.altitude = altitude
            attitude_pub.publish(sp)
            p = PoseStamped()
            p.header.stamp = now
            p.header.frame_id = "world"
            p.pose.position.z = altitude
            p.pose.orientation.w = 1.0
            position_pub.publish(p)
        step += 1
        try:
            r.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == "__main__":
    main()
