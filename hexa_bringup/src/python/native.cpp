// hexa_bringup._native: the C++ definitions the Python tools share with the libraries, so that
// each exists once (issue 9, item 4). Step metrics: hexa_control/step_metrics.h; the scenario
// files' circle: hexa_control::CircleTrajectory::withPeriod. Thin conversions only: the Python
// wrappers (src/hexa_bringup/metrics.py, trajectory.py) hold the tools' conventions.
#include <cmath>
#include <stdexcept>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hexa_control/step_metrics.h"
#include "hexa_control/trajectory.h"

namespace py = pybind11;

namespace {

py::dict stepMetrics(const std::vector<double>& t, const std::vector<double>& y, double t_step,
                     double t_end, double target, double settling_band, double ss_window,
                     double initial) {
  hexa_control::StepWindow w;
  w.t_step = t_step;
  w.t_end = t_end;
  w.target = target;
  w.settling_band = settling_band;
  w.ss_window = ss_window;
  w.initial = initial;
  const hexa_control::StepMetrics m = hexa_control::computeStepMetrics(t, y, w);
  py::dict d;
  d["initial"] = m.initial;
  d["target"] = m.target;
  d["rise_time"] = m.rise_time;
  d["overshoot_percent"] = m.overshoot_percent;
  d["settling_time"] = m.settling_time;
  d["steady_state_error"] = m.steady_state_error;
  d["steady_state_error_percent"] = m.steady_state_error_percent;
  d["steady_state_max_abs_error"] = m.steady_state_max_abs_error;
  return d;
}

py::tuple coupling(const std::vector<double>& t, const std::vector<double>& y, double t_step,
                   double t_end, double y_ref, double recovery_band) {
  const hexa_control::CouplingMetrics c =
      hexa_control::computeCoupling(t, y, t_step, t_end, y_ref, recovery_band);
  return py::make_tuple(c.peak, c.recovery_time);
}

// Positions of the circle at each time (s after its start), one row (x, y, z) per time.
py::array_t<double> circlePositions(const std::vector<double>& center, double radius, double period,
                                    double phase0, const std::vector<double>& times) {
  if (center.size() != 3) throw std::invalid_argument("circle centre must have 3 components");
  const auto circle = hexa_control::CircleTrajectory::withPeriod(
      Eigen::Vector3d(center[0], center[1], center[2]), radius, period, phase0, 0.0);
  py::array_t<double> out({static_cast<py::ssize_t>(times.size()), py::ssize_t{3}});
  auto o = out.mutable_unchecked<2>();
  for (size_t i = 0; i < times.size(); ++i) {
    const Eigen::Vector3d p = circle.sample(times[i]).position;
    for (int k = 0; k < 3; ++k) o(static_cast<py::ssize_t>(i), k) = p[k];
  }
  return out;
}

}  // namespace

// vehicle_loop_py.cpp: hexa_sim::VehicleLoop.
void bindVehicleLoop(py::module& m);

PYBIND11_MODULE(_native, m) {
  m.doc() =
      "C++ definitions shared by the hexa Python tools (step metrics, scenario circle, vehicle "
      "loop)";
  m.def("step_metrics", &stepMetrics, py::arg("t"), py::arg("y"), py::arg("t_step"),
        py::arg("t_end"), py::arg("target"), py::arg("settling_band"), py::arg("ss_window"),
        py::arg("initial"), "hexa_control::computeStepMetrics (initial NaN: sample at t_step)");
  m.def("coupling", &coupling, py::arg("t"), py::arg("y"), py::arg("t_step"), py::arg("t_end"),
        py::arg("y_ref"), py::arg("recovery_band"),
        "hexa_control::computeCoupling -> (peak, recovery_time)");
  m.def("circle_positions", &circlePositions, py::arg("center"), py::arg("radius"),
        py::arg("period"), py::arg("phase0"), py::arg("times"),
        "hexa_control::CircleTrajectory::withPeriod(...).sample(t).position for each t");
  bindVehicleLoop(m);
}
