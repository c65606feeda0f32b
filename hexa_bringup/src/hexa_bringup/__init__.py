"""Shared code of the hexa_bringup Python tools (analyze, replay, scenario_player, status) and
their tests, installed with catkin_python_setup():

  airframe   one reader for airframe files (name or path -> path / dict)
  bags       bag topic discovery and the lockstep step bookkeeping of recorded topics
  metrics    step-response metrics: hexa_control::computeStepMetrics through _native
  trajectory the scenario files' circle: hexa_control::CircleTrajectory through _native
  analyze, scenario, status   the tools' own logic (the scripts are thin entry points)

_native is the pybind11 module built from src/python/native.cpp (links libhexa_control).
"""
