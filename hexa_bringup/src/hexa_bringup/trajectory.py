"""Trajectory generators of the tools: the C++ ones of hexa_control/trajectory.h and
flat_trajectory.h through the pybind11 module _native (one implementation for the scenario
player, analyze, the tests and the controllers).

Knots are (N, 19) arrays of POINT_COLUMNS: time (s from the trajectory's start), then the flat
outputs, world ENU, SI units."""
import math

import numpy as np

from hexa_bringup import _native

POINT_COLUMNS = ("t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "jx", "jy", "jz",
                 "sx", "sy", "sz", "yaw", "yaw_rate", "yaw_acceleration")
CURVES = ("circle", "figure8", "helix")


def circle_positions(center, radius, period, times, phase0=0.0):
    """(N, 3) positions of a horizontal circle at full speed, counter-clockwise seen from above,
    starting at center + radius (cos phase0, sin phase0, 0): phase(t) = phase0 + 2 pi t / period
    (hexa_control::CircleTrajectory::withPeriod), for each t (s after the circle's start)."""
    return _native.circle_positions([float(c) for c in center], float(radius), float(period),
                                    float(phase0), np.asarray(times, float))


def curve_knots(kind, center, size, speed, turns, ramp_time=2.0, climb=0.0, yaw0=0.0,
                yaw_rate=0.0, phase0=0.0, dt=0.02):
    """hexa_control::CurveTrajectory sampled every dt s. `speed` (m/s): the horizontal speed at
    full rate for circle and helix (phase rate speed / size), the peak speed at the crossing for
    figure8 (phase rate speed / (sqrt(2) size))."""
    rate = speed / size if kind != "figure8" else speed / (math.sqrt(2.0) * size)
    return _native.curve_knots(kind, [float(c) for c in center], float(size), float(rate),
                               float(phase0), float(turns), float(ramp_time), float(climb),
                               float(yaw0), float(yaw_rate), float(dt))


def minimum_snap_knots(waypoints, max_speed, max_acceleration, min_segment_time=0.5, yaw=0.0,
                       dt=0.02):
    """hexa_control::MinimumSnap through `waypoints` sampled every dt s:
    {knots, segment_times, waypoint_times}."""
    return _native.minimum_snap_knots([[float(c) for c in w] for w in waypoints],
                                      float(max_speed), float(max_acceleration),
                                      float(min_segment_time), float(yaw), float(dt))


def position_limits(vehicle_file):
    """The Position stage's default limits for an airframe file: mass, gravity, thrust_min,
    thrust_max (N), tilt_max (rad)."""
    return _native.position_limits(vehicle_file)


def feasibility(knots, limits):
    """hexa_control::checkFeasibility of the knots against position_limits(...)."""
    return _native.feasibility(np.asarray(knots, float), limits["mass"], limits["gravity"],
                               limits["thrust_min"], limits["thrust_max"], limits["tilt_max"])


def sample(knots, times):
    """hexa_control::FlatTrajectory(knots) at each time (the knots' time base): (T, 18) points
    (POINT_COLUMNS[1:])."""
    return _native.sample_trajectory(np.asarray(knots, float), [float(t) for t in times])
