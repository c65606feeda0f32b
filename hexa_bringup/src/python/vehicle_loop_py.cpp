// hexa_bringup._native.VehicleLoop: hexa_sim::VehicleLoop for the Python tools (the scenario
// files are parsed and played by hexa_bringup.scenario, as the scenario player does; see
// src/hexa_bringup/vehicle_loop.py). Each computed step can be kept as one dict per chain topic
// whose keys are the message fields ("position.x", "header.stamp.nsecs", ...), the same flat
// names a flattened ROS message has, so that a run compares field by field with a bag.
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hexa_sim/vehicle_loop.h"
#include "points.h"

namespace py = pybind11;

namespace {

using hexa_sim::Stamp;

void put(py::dict& d, const std::string& key, const Eigen::Vector3d& v) {
  d[py::str(key + ".x")] = v.x();
  d[py::str(key + ".y")] = v.y();
  d[py::str(key + ".z")] = v.z();
}

void put(py::dict& d, const std::string& key, const Eigen::VectorXd& v) {
  d[py::str(key)] = std::vector<double>(v.data(), v.data() + v.size());
}

void header(py::dict& d, const Stamp& stamp, const std::string& frame) {
  d["header.stamp.secs"] = stamp.sec;
  d["header.stamp.nsecs"] = stamp.nsec;
  d["header.frame_id"] = frame;
}

py::dict status(const hexa_sim::ControllerStatusRecord& s, std::uint64_t step, const Stamp& stamp,
                const std::string& frame) {
  py::dict d;
  header(d, stamp, frame);
  d["step"] = step;
  d["controller"] = s.controller;
  d["stage"] = s.stage;
  put(d, "attitude_error", s.attitude_error);
  put(d, "rate_command", s.rate_command);
  put(d, "rate_error", s.rate_error);
  put(d, "v_pd", s.v_pd);
  put(d, "v_ad", s.v_ad);
  d["adaptation_frozen"] =
      std::vector<bool>(s.adaptation_frozen.begin(), s.adaptation_frozen.end());
  d["altitude_error"] = s.altitude_error;
  d["thrust"] = s.thrust;
  d["rejected_setpoints"] = s.rejected_setpoints;
  d["late_setpoints"] = s.late_setpoints;
  d["hover_mass"] = s.hover_mass;
  d["hover_thrust_active"] = s.hover_thrust_active;
  d["hover_thrust_refused"] = s.hover_thrust_refused;
  return d;
}

// One step as {topic: {field: value}}, with the frames the nodelets put in the headers.
py::dict toDict(const hexa_sim::StepRecord& r, const std::string& body_frame) {
  py::dict topics;
  const std::string world = "world";
  auto stateDict = [&](const hexa_sim::StateRecord& x) {
    py::dict d;
    header(d, r.stamp, world);
    d["step"] = r.step;
    put(d, "position", x.position);
    put(d, "velocity", x.velocity);
    put(d, "velocity_body", x.velocity_body);
    put(d, "acceleration", x.acceleration);
    d["orientation.x"] = x.orientation.x();
    d["orientation.y"] = x.orientation.y();
    d["orientation.z"] = x.orientation.z();
    d["orientation.w"] = x.orientation.w();
    put(d, "euler", x.euler);
    put(d, "angular_velocity", x.angular_velocity);
    put(d, "rotor_speeds", x.rotor_speeds);
    put(d, "throttle", x.throttle);
    d["on_ground"] = x.on_ground;
    d["allocation_saturated"] =
        std::vector<bool>(r.allocation_saturated.begin(), r.allocation_saturated.end());
    return d;
  };
  topics["state"] = stateDict(r.state);
  if (r.ground_truth) topics["ground_truth"] = stateDict(*r.ground_truth);
  if (r.attitude_setpoint) {
    const hexa_sim::AttitudeSetpointRecord& a = *r.attitude_setpoint;
    py::dict d;
    header(d, r.stamp, body_frame);
    d["step"] = r.step;
    d["roll"] = a.roll;
    d["pitch"] = a.pitch;
    d["yaw"] = a.yaw;
    put(d, "euler_rate", a.euler_rate);
    d["thrust_mode"] = 1;  // THRUST_DIRECT
    d["altitude"] = a.altitude;
    d["thrust"] = a.thrust;
    topics["attitude_setpoint"] = d;
    topics["position_status"] = status(*r.position_status, r.step, r.stamp, world);
  }
  if (r.rate_setpoint) {
    const hexa_sim::RateSetpointRecord& s = *r.rate_setpoint;
    py::dict d;
    header(d, r.stamp, body_frame);
    d["step"] = r.step;
    put(d, "body_rate", s.body_rate);
    d["thrust_mode"] = 1;
    d["thrust"] = s.thrust;
    d["altitude"] = s.altitude;
    topics["rate_setpoint"] = d;
    topics["attitude_status"] = status(*r.attitude_status, r.step, r.stamp, body_frame);
  }
  {
    py::dict d;
    header(d, r.stamp, body_frame);
    d["step"] = r.step;
    put(d, "torque", r.torque_thrust.head<3>().eval());
    d["thrust"] = r.torque_thrust(3);
    topics["torque_thrust"] = d;
    topics["rate_status"] = status(r.rate_status, r.step, r.stamp, body_frame);
  }
  {
    const hexa_sim::AllocationRecord& a = r.allocation;
    py::dict d;
    header(d, r.stamp, body_frame);  // the torque_thrust header
    d["step"] = r.step;
    d["strategy"] = a.strategy;
    put(d, "demanded_torque", a.demanded.tail<3>().eval());
    d["demanded_thrust"] = a.demanded(0);
    put(d, "achieved_torque", a.achieved.tail<3>().eval());
    d["achieved_thrust"] = a.achieved(0);
    d["axis_saturated"] = std::vector<bool>(a.axis_saturated.begin(), a.axis_saturated.end());
    d["axis_controllable"] =
        std::vector<bool>(a.axis_controllable.begin(), a.axis_controllable.end());
    d["rotor_saturated"] = a.rotor_saturated;
    put(d, "rotor_efficiency", a.rotor_efficiency);
    d["condition_number"] = a.condition_number;
    d["rejected_inputs"] = a.rejected_inputs;
    d["out_of_sequence_demands"] = std::uint64_t{0};  // the loop hands over each step's demand once
    topics["allocation_status"] = d;
    py::dict s;
    header(s, r.stamp, body_frame);
    s["step"] = r.step;
    put(s, "speeds", r.rotor_speed_cmd);
    topics["rotor_speed_cmd"] = s;
  }
  if (r.motor_cmd.size() > 0) {
    py::dict d;
    header(d, r.stamp, world);  // the state header
    d["step"] = r.step;
    put(d, "throttle", r.motor_cmd);
    topics["motor_cmd"] = d;
  }
  return topics;
}

Stamp stampOf(std::int64_t secs, std::int64_t nsecs) {
  Stamp s;
  s.sec = secs;
  s.nsec = nsecs;
  return s;
}

// The columns of a compact trace row (take_trace): what a campaign's metrics need, without
// building a dict per topic and step (several times the cost of the step itself).
const std::vector<std::string> kTraceColumns{
    "time", "x", "y", "z",         "roll",           "pitch",           "yaw",
    "p",    "q", "r", "on_ground", "axis_saturated", "rotor_saturated", "finite"};

// The truth (ground_truth with a sensor model): the metrics judge the vehicle, not its sensors.
void appendTraceRow(std::vector<double>& out, const hexa_sim::StepRecord& r) {
  const hexa_sim::StateRecord& x = r.ground_truth ? *r.ground_truth : r.state;
  bool axis_saturated = false, rotor_saturated = false;
  for (bool b : r.allocation.axis_saturated) axis_saturated = axis_saturated || b;
  for (bool b : r.allocation.rotor_saturated) rotor_saturated = rotor_saturated || b;
  const bool finite = x.position.allFinite() && x.velocity.allFinite() && x.euler.allFinite() &&
                      x.angular_velocity.allFinite() && x.rotor_speeds.allFinite();
  const double row[] = {r.time,
                        x.position.x(),
                        x.position.y(),
                        x.position.z(),
                        x.euler.x(),
                        x.euler.y(),
                        x.euler.z(),
                        x.angular_velocity.x(),
                        x.angular_velocity.y(),
                        x.angular_velocity.z(),
                        x.on_ground ? 1.0 : 0.0,
                        axis_saturated ? 1.0 : 0.0,
                        rotor_saturated ? 1.0 : 0.0,
                        finite ? 1.0 : 0.0};
  out.insert(out.end(), std::begin(row), std::end(row));
}

// The loop with the steps it computed kept as dicts (when recording) or as trace rows.
class PyLoop {
 public:
  PyLoop(const std::vector<std::pair<std::string, std::string>>& parameters,
         const std::string& config_dir) {
    // The airframes first (every other parameter may depend on them), then the rest in order.
    std::string airframe = "hexa_x_paper", plant_airframe;
    for (const auto& [name, value] : parameters) {
      if (name == "airframe") airframe = value;
      if (name == "plant_airframe") plant_airframe = value;
    }
    hexa_sim::LoopConfig config = hexa_sim::makeConfig(
        hexa_sim::airframePath(airframe, config_dir),
        plant_airframe.empty() ? "" : hexa_sim::airframePath(plant_airframe, config_dir));
    for (const auto& [name, value] : parameters) {
      if (name != "airframe" && name != "plant_airframe")
        hexa_sim::setParameter(config, name, value, config_dir);
    }
    loop_ = std::make_unique<hexa_sim::VehicleLoop>(config);
    body_frame_ = config.tf_prefix + "base_link";
    loop_->onStep([this](const hexa_sim::StepRecord& r) {
      if (recording_) records_.append(toDict(r, body_frame_));
      if (tracing_) appendTraceRow(trace_, r);
    });
  }

  hexa_sim::VehicleLoop& loop() { return *loop_; }
  void record(bool on) { recording_ = on; }
  py::list takeRecords() {
    py::list out = records_;
    records_ = py::list();
    return out;
  }
  void trace(bool on) { tracing_ = on; }
  py::array_t<double> takeTrace() {
    const auto columns = static_cast<py::ssize_t>(kTraceColumns.size());
    py::array_t<double> out({static_cast<py::ssize_t>(trace_.size()) / columns, columns});
    std::copy(trace_.begin(), trace_.end(), out.mutable_data());
    trace_.clear();
    return out;
  }

 private:
  std::unique_ptr<hexa_sim::VehicleLoop> loop_;
  std::string body_frame_;
  bool recording_ = false;
  py::list records_;
  bool tracing_ = false;
  std::vector<double> trace_;
};

}  // namespace

void bindVehicleLoop(py::module& m) {
  py::class_<PyLoop>(m, "VehicleLoop",
                     "hexa_sim::VehicleLoop: the lockstep chain of sim.launch in one process")
      .def(py::init<const std::vector<std::pair<std::string, std::string>>&, const std::string&>(),
           py::arg("parameters"), py::arg("config_dir"),
           "parameters: (name, text value) pairs, sim.launch's argument names "
           "(hexa_sim::setParameter); airframes are names in config_dir or absolute paths")
      .def(
          "run_to", [](PyLoop& l, std::uint64_t step) { l.loop().runTo(step); }, py::arg("step"),
          "compute and integrate until state `step` is answered; hold there")
      .def_property_readonly("step", [](PyLoop& l) { return l.loop().step(); })
      .def_property_readonly("computed", [](PyLoop& l) { return l.loop().computed(); })
      .def_property_readonly("rate", [](PyLoop& l) { return l.loop().config().rate; })
      .def_property_readonly("stamp",
                             [](PyLoop& l) {
                               const Stamp s = l.loop().stamp();
                               return py::make_tuple(s.sec, s.nsec);
                             })
      .def_property_readonly("first_state",
                             [](PyLoop& l) {
                               // Position and yaw of the state held at (the scenario's held values
                               // start from it).
                               const hexa_sim::StateRecord& x = l.loop().last().state;
                               return py::make_tuple(x.position.x(), x.position.y(), x.position.z(),
                                                     x.euler.z());
                             })
      .def("record", &PyLoop::record, py::arg("on") = true,
           "keep every computed step from now on (take_records returns them)")
      .def("take_records", &PyLoop::takeRecords,
           "the kept steps, oldest first, as {topic: {field: value}}; clears them")
      .def("trace", &PyLoop::trace, py::arg("on") = true,
           "keep one row of TRACE_COLUMNS per computed step from now on (take_trace)")
      .def("take_trace", &PyLoop::takeTrace,
           "the kept rows, oldest first, as a (steps, len(TRACE_COLUMNS)) array; clears them")
      .def(
          "send_rate_setpoint",
          [](PyLoop& l, double p, double q, double r, bool direct, double thrust, double altitude,
             std::int64_t secs, std::int64_t nsecs) {
            hexa_sim::RateSetpointInput in;
            in.body_rate = Eigen::Vector3d(p, q, r);
            in.direct_thrust = direct;
            in.thrust = thrust;
            in.altitude = altitude;
            in.stamp = stampOf(secs, nsecs);
            l.loop().send(in);
          },
          py::arg("p"), py::arg("q"), py::arg("r"), py::arg("direct_thrust"), py::arg("thrust"),
          py::arg("altitude"), py::arg("secs"), py::arg("nsecs"))
      .def(
          "send_attitude_setpoint",
          [](PyLoop& l, double roll, double pitch, double yaw, bool direct, double thrust,
             double altitude, std::int64_t secs, std::int64_t nsecs) {
            hexa_sim::AttitudeSetpointInput in;
            in.roll = roll;
            in.pitch = pitch;
            in.yaw = yaw;
            in.direct_thrust = direct;
            in.thrust = thrust;
            in.altitude = altitude;
            in.stamp = stampOf(secs, nsecs);
            l.loop().send(in);
          },
          py::arg("roll"), py::arg("pitch"), py::arg("yaw"), py::arg("direct_thrust"),
          py::arg("thrust"), py::arg("altitude"), py::arg("secs"), py::arg("nsecs"))
      .def(
          "send_position_setpoint",
          [](PyLoop& l, double x, double y, double z, double qz, double qw, std::int64_t secs,
             std::int64_t nsecs) {
            hexa_sim::PositionSetpointInput in;
            in.position = Eigen::Vector3d(x, y, z);
            in.orientation = Eigen::Quaterniond(qw, 0.0, 0.0, qz);
            in.stamp = stampOf(secs, nsecs);
            l.loop().send(in);
          },
          py::arg("x"), py::arg("y"), py::arg("z"), py::arg("qz"), py::arg("qw"), py::arg("secs"),
          py::arg("nsecs"))
      .def(
          "send_trajectory",
          [](PyLoop& l, const Eigen::MatrixXd& points, const std::vector<std::int64_t>& tfs_secs,
             const std::vector<std::int64_t>& tfs_nsecs, bool append, const std::string& frame_id,
             std::int64_t secs, std::int64_t nsecs) {
            if (points.cols() != hexa_bringup_native::kPointColumns ||
                tfs_secs.size() != static_cast<std::size_t>(points.rows()) ||
                tfs_nsecs.size() != tfs_secs.size())
              throw std::invalid_argument("points: (N, 18) rows, one time_from_start each");
            hexa_sim::TrajectoryInput in;
            for (Eigen::Index i = 0; i < points.rows(); ++i) {
              in.time_from_start.push_back(stampOf(tfs_secs[i], tfs_nsecs[i]));
              in.points.push_back(hexa_bringup_native::pointFromRow(points.row(i), 0));
            }
            in.append = append;
            in.frame_id = frame_id;
            in.stamp = stampOf(secs, nsecs);
            l.loop().send(in);
          },
          py::arg("points"), py::arg("tfs_secs"), py::arg("tfs_nsecs"), py::arg("append"),
          py::arg("frame_id"), py::arg("secs"), py::arg("nsecs"),
          "hexa_msgs/FlatTrajectory: rows of trajectory.POINT_COLUMNS[1:] (no time), each with its "
          "time_from_start as ros::Duration (secs, nsecs)")
      .def(
          "send_disturbance",
          [](PyLoop& l, const std::vector<double>& force, const std::vector<double>& torque,
             const std::string& frame_id, std::int64_t secs, std::int64_t nsecs) {
            if (force.size() != 3 || torque.size() != 3)
              throw std::invalid_argument("force and torque need 3 components");
            hexa_sim::DisturbanceInput in;
            in.force = Eigen::Vector3d(force[0], force[1], force[2]);
            in.torque = Eigen::Vector3d(torque[0], torque[1], torque[2]);
            in.frame_id = frame_id;
            in.stamp = stampOf(secs, nsecs);
            l.loop().send(in);
          },
          py::arg("force"), py::arg("torque"), py::arg("frame_id"), py::arg("secs"),
          py::arg("nsecs"))
      .def(
          "send_rotor_fault",
          [](PyLoop& l, int rotor, double efficiency, std::int64_t secs, std::int64_t nsecs) {
            hexa_sim::RotorFaultInput in;
            in.rotor = rotor;
            in.efficiency = efficiency;
            in.stamp = stampOf(secs, nsecs);
            l.loop().send(in);
          },
          py::arg("rotor"), py::arg("efficiency"), py::arg("secs"), py::arg("nsecs"));
  m.attr("TRACE_COLUMNS") = kTraceColumns;
  m.def("due_step", &hexa_sim::dueStep, py::arg("start_step"), py::arg("start_time"), py::arg("t"),
        py::arg("rate"), "hexa_sim::dueStep (= scenario.due_step)");
}
