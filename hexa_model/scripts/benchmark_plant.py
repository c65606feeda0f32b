#!/usr/bin/python3
"""Plant benchmark (not a test): prints a table of

  1. the library's step cost (ns/step, median over repeats, from plant_step_benchmark), and
  2. the plant nodelet's lockstep steps/s at real_time_factor 0 with a trivial command echo
     (hexa_model/CommandEcho), in one nodelet manager and as two processes, with and without
     odom/tf/clock publishing.

Starts its own roscore on a free port and stops everything it started.
Usage: rosrun hexa_model benchmark_plant.py [--vehicle-file F] [--seconds S] [--repeats N]
"""
import argparse
import os
import signal
import socket
import statistics
import subprocess
import sys
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def find_tool(name):
    out = subprocess.run(["catkin_find", "--first-only", "hexa_model", name], capture_output=True, text=True)
    path = out.stdout.strip().splitlines()
    if not path:
        sys.exit("cannot find %s (build hexa_model first and source the workspace)" % name)
    return path[0]


def default_vehicle_file():
    out = subprocess.run(["rospack", "find", "hexa_description"], capture_output=True, text=True)
    return os.path.join(out.stdout.strip(), "config", "hexa_x_paper.yaml")


def stop(proc):
    """Stops a process group this script started (SIGINT, then SIGKILL)."""
    if proc.poll() is not None:
        return
    os.killpg(proc.pid, signal.SIGINT)
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


def library_cost(vehicle_file):
    out = subprocess.run([find_tool("plant_step_benchmark"), vehicle_file], capture_output=True, text=True,
                         check=True).stdout
    rows = []
    for line in out.splitlines():
        if line.startswith("#") or not line.strip():
            continue
        name, median, minimum = line.split("\t")
        rows.append((name, float(median), float(minimum)))
    return rows


def lockstep_rate(vehicle_file, separate, publish_extras, seconds, repeats):
    """Median steps/s over `repeats` windows of `seconds`, measured from plant_status."""
    import rospy
    from hexa_msgs.msg import PlantStatus

    args = ["roslaunch", "hexa_model", "benchmark_lockstep.launch", "vehicle_file:=" + vehicle_file,
            "separate_processes:=" + ("true" if separate else "false"),
            "odom_decimation:=" + ("10" if publish_extras else "1000000000"),
            "publish_clock:=" + ("true" if publish_extras else "false")]
    launch = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    samples = []  # (wall time, step)
    sub = rospy.Subscriber("/hexa/plant_status", PlantStatus, lambda m: samples.append((time.monotonic(), m.step)))
    try:
        deadline = time.monotonic() + 30.0
        while len(samples) < 3 and time.monotonic() < deadline:  # started and warmed up
            time.sleep(0.1)
        if len(samples) < 3:
            return None
        rates = []
        for _ in range(repeats):
            t0, s0 = samples[-1]
            time.sleep(seconds)
            t1, s1 = samples[-1]
            if t1 > t0:
                rates.append((s1 - s0) / (t1 - t0))
        return statistics.median(rates) if rates else None
    finally:
        sub.unregister()
        stop(launch)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--vehicle-file", default=None)
    parser.add_argument("--seconds", type=float, default=3.0, help="length of one measuring window (s)")
    parser.add_argument("--repeats", type=int, default=3, help="windows per configuration")
    args = parser.parse_args()
    vehicle_file = args.vehicle_file or default_vehicle_file()

    print("hexa_model plant benchmark  (%s, %d cores, load average %.1f)"
          % (os.path.basename(vehicle_file), os.cpu_count(), os.getloadavg()[0]))
    print()
    print("1. Library step cost: MultirotorPlant::setThrottle + step (RK4, dt = 1 ms)")
    print("   %-32s %14s %14s %16s" % ("configuration", "median ns/step", "min ns/step", "max rate (kHz)"))
    for name, median, minimum in library_cost(vehicle_file):
        print("   %-32s %14.0f %14.0f %16.0f" % (name, median, minimum, 1e6 / median))
    print()

    port = free_port()
    os.environ["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
    roscore = subprocess.Popen(["roscore", "-p", str(port)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)
    try:
        import rosgraph
        deadline = time.monotonic() + 20.0
        while not rosgraph.is_master_online() and time.monotonic() < deadline:
            time.sleep(0.2)
        import rospy
        rospy.init_node("benchmark_plant", anonymous=True, disable_signals=True)
        print("2. Plant nodelet in lockstep, real_time_factor 0, CommandEcho answering every state")
        print("   (median over %d windows of %.0f s; sim speed = steps/s / 1000 at 1 kHz)" % (args.repeats, args.seconds))
        print("   %-44s %12s %12s" % ("configuration", "steps/s", "x real time"))
        for separate in (False, True):
            for extras in (True, False):
                name = "%s, %s" % ("two processes" if separate else "one manager",
                                   "odom+tf/10 steps, /clock" if extras else "state only")
                rate = lockstep_rate(vehicle_file, separate, extras, args.seconds, args.repeats)
                if rate is None:
                    print("   %-44s %12s" % (name, "no data"))
                else:
                    print("   %-44s %12.0f %12.1f" % (name, rate, rate / 1000.0))
    finally:
        stop(roscore)


if __name__ == "__main__":
    main()
