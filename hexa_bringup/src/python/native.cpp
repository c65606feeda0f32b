// hexa_bringup._native: the C++ definitions the Python tools share with the libraries, so that
// each exists once (issue 9, item 4). Step metrics: hexa_control/step_metrics.h; the scenario
// files' circle: hexa_control::CircleTrajectory::withPeriod. Thin conversions only: the Python
// wrappers (src/hexa_bringup/metrics.py, trajectory.py) hold the tools' conventions.
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hexa_control/flat_trajectory.h"
#include "hexa_control/position_stage.h"
#include "hexa_control/settings.h"
#include "hexa_control/step_metrics.h"
#include "hexa_control/trajectory.h"
#include "hexa_control/vehicle_model.h"
#include "hexa_model/vehicle_params_io.h"
#include "points.h"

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

namespace hc = hexa_control;
using hexa_bringup_native::kPointColumns;

Eigen::MatrixXd knotsToArray(const std::vector<hc::FlatKnot>& knots) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(knots.size()), kPointColumns + 1);
  for (std::size_t i = 0; i < knots.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    out(r, 0) = knots[i].time;
    hexa_bringup_native::pointToRow(knots[i].point, out.row(r), 1);
  }
  return out;
}

std::vector<hc::FlatKnot> arrayToKnots(const Eigen::MatrixXd& a) {
  if (a.cols() != kPointColumns + 1)
    throw std::invalid_argument("knots: (N, 19) rows of trajectory.POINT_COLUMNS");
  std::vector<hc::FlatKnot> knots;
  for (Eigen::Index r = 0; r < a.rows(); ++r)
    knots.push_back({a(r, 0), hexa_bringup_native::pointFromRow(a.row(r), 1)});
  return knots;
}

Eigen::Vector3d vec3(const std::vector<double>& v, const char* what) {
  if (v.size() != 3) throw std::invalid_argument(std::string(what) + " must have 3 components");
  return {v[0], v[1], v[2]};
}

// hexa_control::CurveTrajectory sampled every dt (hexa_control::sampleKnots).
Eigen::MatrixXd curveKnots(const std::string& kind, const std::vector<double>& center, double size,
                           double phase_rate, double phase0, double turns, double ramp_time,
                           double climb, double yaw0, double yaw_rate, double dt) {
  hc::CurveOptions o;
  if (kind == "circle") {
    o.kind = hc::CurveKind::kCircle;
  } else if (kind == "figure8") {
    o.kind = hc::CurveKind::kFigure8;
  } else if (kind == "helix") {
    o.kind = hc::CurveKind::kHelix;
  } else {
    throw std::invalid_argument("curve kind must be circle, figure8 or helix, not '" + kind + "'");
  }
  o.center = vec3(center, "centre");
  o.size = size;
  o.phase_rate = phase_rate;
  o.phase0 = phase0;
  o.turns = turns;
  o.ramp_time = ramp_time;
  o.climb = climb;
  o.yaw0 = yaw0;
  o.yaw_rate = yaw_rate;
  return knotsToArray(hc::sampleKnots(hc::CurveTrajectory(o), dt));
}

py::dict minimumSnapKnots(const std::vector<std::vector<double>>& waypoints, double max_speed,
                          double max_acceleration, double min_segment_time, double yaw, double dt) {
  std::vector<Eigen::Vector3d> w;
  for (const auto& p : waypoints) w.push_back(vec3(p, "a waypoint"));
  hc::MinimumSnapOptions o;
  o.max_speed = max_speed;
  o.max_acceleration = max_acceleration;
  o.min_segment_time = min_segment_time;
  o.yaw = yaw;
  const hc::MinimumSnap traj(w, o);
  py::dict d;
  d["knots"] = knotsToArray(hc::sampleKnots(traj, dt));
  d["segment_times"] = traj.segmentTimes();
  d["waypoint_times"] = traj.waypointTimes();
  return d;
}

// The position stage's limits for an airframe file (the nodelet's defaults: PositionSettings).
py::dict positionLimits(const std::string& vehicle_file) {
  const hexa_model::VehicleParams v = hexa_model::loadVehicleParams(vehicle_file);
  const hc::PositionSettings s =
      hc::withDerivedLimits(hc::PositionSettings(), {v.mass, v.gravity}, hc::maxTotalThrust(v));
  py::dict d;
  d["mass"] = v.mass;
  d["gravity"] = v.gravity;
  d["thrust_min"] = s.limits.thrust_min;
  d["thrust_max"] = s.limits.thrust_max;
  d["tilt_max"] = s.limits.tilt;
  return d;
}

py::dict feasibility(const Eigen::MatrixXd& knots, double mass, double gravity, double thrust_min,
                     double thrust_max, double tilt_max) {
  const hc::FeasibilityReport r =
      hc::checkFeasibility(arrayToKnots(knots), {mass, gravity, thrust_min, thrust_max, tilt_max});
  py::dict d;
  d["feasible"] = r.feasible;
  d["reason"] = r.reason;
  d["max_speed"] = r.max_speed;
  d["max_acceleration"] = r.max_acceleration;
  d["max_thrust"] = r.max_thrust;
  d["min_thrust"] = r.min_thrust;
  d["max_tilt"] = r.max_tilt;
  d["max_body_rate"] = r.max_body_rate;
  return d;
}

// hexa_control::FlatTrajectory of `knots` (absolute times) sampled at `times`: (T, 18) points.
Eigen::MatrixXd sampleTrajectory(const Eigen::MatrixXd& knots, const std::vector<double>& times) {
  const hc::FlatTrajectory traj(arrayToKnots(knots));
  Eigen::MatrixXd out(static_cast<Eigen::Index>(times.size()), kPointColumns);
  for (std::size_t i = 0; i < times.size(); ++i)
    hexa_bringup_native::pointToRow(traj.sample(times[i]), out.row(static_cast<Eigen::Index>(i)),
                                    0);
  return out;
}

// The position stage's reference at each recorded state (what it flew): the stage is given the
// recorded inputs at the steps they took effect (inputs_applied), in order, and stepped through
// the states. inputs: (step, "pose", (x, y, z, yaw)) or (step, "trajectory", (start, start_now,
// append, knots (N, 19) with times from start)). Returns {reference: (N, 7) position, velocity,
// yaw; refused: inputs the stage refused}.
py::dict referenceTrack(const std::string& vehicle_file, const std::vector<std::uint64_t>& steps,
                        const std::vector<double>& times, const Eigen::MatrixXd& positions,
                        const std::vector<double>& yaws, const py::list& inputs) {
  const hexa_model::VehicleParams v = hexa_model::loadVehicleParams(vehicle_file);
  const hc::PositionPlantConstants plant{v.mass, v.gravity};
  const double max_thrust = hc::maxTotalThrust(v);
  hc::PositionStage stage(plant, max_thrust,
                          hc::withDerivedLimits(hc::PositionSettings(), plant, max_thrust));
  if (positions.rows() != static_cast<Eigen::Index>(steps.size()) || positions.cols() != 3 ||
      times.size() != steps.size() || yaws.size() != steps.size())
    throw std::invalid_argument("steps, times, positions (N, 3) and yaws must match");
  Eigen::MatrixXd out(static_cast<Eigen::Index>(steps.size()), 7);
  std::size_t next = 0, refused = 0;
  std::optional<hc::PositionSettings> none;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    hc::PositionStageInput in;
    in.time = times[i];
    in.position = positions.row(static_cast<Eigen::Index>(i)).transpose();
    in.yaw = yaws[i];
    for (; next < inputs.size(); ++next) {
      const auto item = inputs[next].cast<py::tuple>();
      if (item[0].cast<std::uint64_t>() > steps[i]) break;
      const std::string kind = item[1].cast<std::string>();
      const auto payload = item[2].cast<py::tuple>();
      if (kind == "pose") {
        const Eigen::Vector3d p(payload[0].cast<double>(), payload[1].cast<double>(),
                                payload[2].cast<double>());
        if (!p.allFinite() || !std::isfinite(payload[3].cast<double>())) {
          ++refused;
          continue;
        }
        stage.setTarget(hc::SetpointTrajectory(p, payload[3].cast<double>()).sample(0.0));
      } else {
        hc::TrajectoryCommand c;
        c.start = payload[0].cast<double>();
        c.start_now = payload[1].cast<bool>();
        c.append = payload[2].cast<bool>();
        c.knots = arrayToKnots(payload[3].cast<Eigen::MatrixXd>());
        if (!stage.setTrajectory(c, in).empty()) ++refused;
      }
    }
    const hc::PositionStageOutput o = stage.step(in, i == 0 ? NAN : times[i] - times[i - 1], none);
    const auto r = static_cast<Eigen::Index>(i);
    out.block<1, 3>(r, 0) = o.reference.position.transpose();
    out.block<1, 3>(r, 3) = o.reference.velocity.transpose();
    out(r, 6) = o.reference.yaw;
  }
  py::dict d;
  d["reference"] = out;
  d["refused"] = refused;
  return d;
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
  m.def("curve_knots", &curveKnots, py::arg("kind"), py::arg("center"), py::arg("size"),
        py::arg("phase_rate"), py::arg("phase0"), py::arg("turns"), py::arg("ramp_time"),
        py::arg("climb"), py::arg("yaw0"), py::arg("yaw_rate"), py::arg("dt"),
        "hexa_control::CurveTrajectory sampled every dt: (N, 19) rows of POINT_COLUMNS");
  m.def("minimum_snap_knots", &minimumSnapKnots, py::arg("waypoints"), py::arg("max_speed"),
        py::arg("max_acceleration"), py::arg("min_segment_time"), py::arg("yaw"), py::arg("dt"),
        "hexa_control::MinimumSnap sampled every dt: {knots, segment_times, waypoint_times}");
  m.def("position_limits", &positionLimits, py::arg("vehicle_file"),
        "the Position stage's default thrust and tilt limits for an airframe file");
  m.def("feasibility", &feasibility, py::arg("knots"), py::arg("mass"), py::arg("gravity"),
        py::arg("thrust_min"), py::arg("thrust_max"), py::arg("tilt_max"),
        "hexa_control::checkFeasibility");
  m.def("sample_trajectory", &sampleTrajectory, py::arg("knots"), py::arg("times"),
        "hexa_control::FlatTrajectory(knots).sample(t) for each t: (T, 18) points");
  m.def("reference_track", &referenceTrack, py::arg("vehicle_file"), py::arg("steps"),
        py::arg("times"), py::arg("positions"), py::arg("yaws"), py::arg("inputs"),
        "hexa_control::PositionStage's reference at each state, given the recorded inputs");
  bindVehicleLoop(m);
}
