#include "hexa_model/vehicle_params_io.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace hexa_model {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

class Reader {
 public:
  Reader(const YAML::Node& root, std::string origin) : root_(root), origin_(std::move(origin)) {}

  YAML::Node node(const YAML::Node& parent, const std::string& key, const std::string& path) const {
    const YAML::Node n = parent[key];
    if (!n) fail(path, "is missing");
    return n;
  }

  double number(const YAML::Node& parent, const std::string& key, const std::string& path) const {
    const YAML::Node n = node(parent, key, path);
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(path, "must be a number");
    }
    return 0.0;
  }

  Eigen::Vector3d vector3(const YAML::Node& parent, const std::string& key) const {
    const YAML::Node n = node(parent, key, key);
    if (!n.IsSequence() || n.size() != 3) fail(key, "must be a list of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(key, "must be a list of 3 numbers");
      }
    }
    return v;
  }

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw std::runtime_error(origin_ + ": vehicle parameter '" + path + "' " + what);
  }

  const YAML::Node& root() const { return root_; }

 private:
  YAML::Node root_;
  std::string origin_;
};

VehicleParams parse(const YAML::Node& root, const std::string& origin) {
  const Reader r(root, origin);
  if (!root.IsMap()) r.fail("<root>", "must be a map");
  VehicleParams p;
  try {
    p.name = r.node(root, "name", "name").as<std::string>();
  } catch (const YAML::Exception&) {
    r.fail("name", "must be a string");
  }
  p.mass = r.number(root, "mass", "mass");
  p.gravity = r.number(root, "gravity", "gravity");
  const YAML::Node inertia = r.node(root, "inertia", "inertia");
  const double xx = r.number(inertia, "xx", "inertia.xx");
  const double yy = r.number(inertia, "yy", "inertia.yy");
  const double zz = r.number(inertia, "zz", "inertia.zz");
  const double xy = r.number(inertia, "xy", "inertia.xy");
  const double xz = r.number(inertia, "xz", "inertia.xz");
  const double yz = r.number(inertia, "yz", "inertia.yz");
  p.inertia << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  p.rotor_inertia = r.number(root, "rotor_inertia", "rotor_inertia");
  p.thrust_coefficient = r.number(root, "thrust_coefficient", "thrust_coefficient");
  p.torque_coefficient = r.number(root, "torque_coefficient", "torque_coefficient");
  p.linear_drag = r.vector3(root, "linear_drag");
  p.angular_drag = r.vector3(root, "angular_drag");

  const YAML::Node rotors = r.node(root, "rotors", "rotors");
  if (!rotors.IsSequence()) r.fail("rotors", "must be a list of {angle, arm, spin}");
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    const std::string path = "rotors[" + std::to_string(i) + "]";
    RotorGeometry g;
    g.angle = r.number(rotors[i], "angle", path + ".angle") * kDegToRad;
    g.arm = r.number(rotors[i], "arm", path + ".arm");
    std::string spin;
    try {
      spin = r.node(rotors[i], "spin", path + ".spin").as<std::string>();
    } catch (const YAML::Exception&) {
      r.fail(path + ".spin", "must be cw or ccw");
    }
    if (spin == "cw") {
      g.spin = Spin::kClockwise;
    } else if (spin == "ccw") {
      g.spin = Spin::kCounterClockwise;
    } else {
      r.fail(path + ".spin", "must be cw or ccw (seen from above), not '" + spin + "'");
    }
    p.rotors.push_back(g);
  }

  const YAML::Node motor = r.node(root, "motor", "motor");
  p.motor.time_constant = r.number(motor, "time_constant", "motor.time_constant");
  p.motor.gain = r.number(motor, "gain", "motor.gain");
  p.motor.bias = r.number(motor, "bias", "motor.bias");
  p.motor.speed_min = r.number(motor, "speed_min", "motor.speed_min");
  p.motor.speed_max = r.number(motor, "speed_max", "motor.speed_max");

  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(origin + ": " + e.what());
  }
  return p;
}

}  // namespace

VehicleParams parseVehicleParams(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(origin + ": not valid YAML: " + e.what());
  }
  return parse(root, origin);
}

VehicleParams loadVehicleParams(const std::string& yaml_path) {
  std::ifstream in(yaml_path);
  if (!in) throw std::runtime_error("cannot open vehicle file '" + yaml_path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parseVehicleParams(text.str(), yaml_path);
}

}  // namespace hexa_model
