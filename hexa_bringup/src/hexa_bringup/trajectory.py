"""Trajectory generators of the tools: the C++ ones of hexa_control/trajectory.h through the
pybind11 module _native (one implementation for the scenario player and the controllers)."""
import numpy as np

from hexa_bringup import _native


def circle_positions(center, radius, period, times, phase0=0.0):
    """(N, 3) positions of a horizontal circle at full speed, counter-clockwise seen from above,
    starting at center + radius (cos phase0, sin phase0, 0): phase(t) = phase0 + 2 pi t / period
    (hexa_control::CircleTrajectory::withPeriod), for each t (s after the circle's start)."""
    return _native.circle_positions([float(c) for c in center], float(radius), float(period),
                                    float(phase0), np.asarray(times, float))
