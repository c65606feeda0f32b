#include "hexa_model/environment_io.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace hexa_model {
namespace {

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const {
    const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw std::runtime_error(origin_ + ":" + std::to_string(line) + ": environment key '" + key +
                             "' " + what);
  }

  double number(const YAML::Node& n, const std::string& key) const {
    try {
      const double v = n.as<double>();
      if (std::isfinite(v) && n.Tag() != "tag:yaml.org,2002:bool" && !isBool(n)) return v;
    } catch (const YAML::Exception&) {
    }
    fail(n, key, "must be a finite number");
  }

  std::uint64_t unsignedInteger(const YAML::Node& n, const std::string& key) const {
    try {
      const long long v = n.as<long long>();
      if (v >= 0) return static_cast<std::uint64_t>(v);
    } catch (const YAML::Exception&) {
    }
    fail(n, key, "must be an integer >= 0");
  }

  Eigen::Vector3d vector3(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, key, "must be a list of 3 numbers [x, y, z]");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = number(n[i], key);
    return v;
  }

  // Calls the handler of every key of `section`; an unknown key is refused with the known ones.
  void each(const YAML::Node& section, const std::string& name,
            const std::map<std::string, std::function<void(const YAML::Node&, const std::string&)>>&
                handlers) const {
    if (!section.IsMap()) fail(section, name, "must be a map of keys");
    for (const auto& item : section) {
      const std::string key = item.first.as<std::string>();
      std::string path = name;
      if (!path.empty()) path += '/';
      path += key;
      const auto h = handlers.find(key);
      if (h == handlers.end()) {
        std::string known;
        for (const auto& k : handlers) {
          if (!known.empty()) known += ", ";
          known += k.first;
        }
        fail(item.first, path, "is unknown (known: " + known + ")");
      }
      h->second(item.second, path);
    }
  }

 private:
  static bool isBool(const YAML::Node& n) {
    const std::string& s = n.Scalar();
    return s == "true" || s == "false" || s == "True" || s == "False" || s == "yes" || s == "no";
  }
  std::string origin_;
};

}  // namespace

EnvironmentParams parseEnvironment(const std::string& yaml_text, const std::string& origin,
                                   double plant_rate) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(origin + ":" + std::to_string(e.mark.line + 1) +
                             ": not valid YAML: " + e.msg);
  }
  EnvironmentParams p;
  if (root.IsNull()) return p;  // an empty file: nominal
  const Reader r(origin);
  using Handlers =
      std::map<std::string, std::function<void(const YAML::Node&, const std::string&)>>;
  auto num = [&r](double& field) {
    return [&r, &field](const YAML::Node& n, const std::string& k) { field = r.number(n, k); };
  };
  auto seed = [&r](std::uint64_t& field) {
    return [&r, &field](const YAML::Node& n, const std::string& k) {
      field = r.unsignedInteger(n, k);
    };
  };
  SensorParams& s = p.sensors;
  const Handlers wind{
      {"mean", [&](const YAML::Node& n, const std::string& k) { p.wind.mean = r.vector3(n, k); }},
      {"turbulence_w20", num(p.wind.turbulence_w20)},
      {"seed", seed(p.wind.seed)}};
  const Handlers battery{{"drain_rate", num(p.battery.drain_rate)}};
  const Handlers sensors{{"gyro_noise", num(s.gyro_noise)},
                         {"gyro_bias", num(s.gyro_bias)},
                         {"gyro_bias_walk", num(s.gyro_bias_walk)},
                         {"attitude_noise", num(s.attitude_noise)},
                         {"position_noise", num(s.position_noise)},
                         {"velocity_noise", num(s.velocity_noise)},
                         {"acceleration_noise", num(s.acceleration_noise)},
                         {"delay_steps",
                          [&](const YAML::Node& n, const std::string& k) {
                            const std::uint64_t v = r.unsignedInteger(n, k);
                            if (v > 1000) r.fail(n, k, "must be an integer in [0, 1000] steps");
                            s.delay_steps = static_cast<int>(v);
                          }},
                         {"estimate_rate", num(s.estimate_rate)},
                         {"seed", seed(s.seed)}};
  const Handlers top{
      {"description", [](const YAML::Node&, const std::string&) {}},
      {"wind", [&](const YAML::Node& n, const std::string& k) { r.each(n, k, wind); }},
      {"battery", [&](const YAML::Node& n, const std::string& k) { r.each(n, k, battery); }},
      {"sensors", [&](const YAML::Node& n, const std::string& k) { r.each(n, k, sensors); }}};
  r.each(root, "", top);
  try {
    p.validate(plant_rate);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(origin + ": environment key " + e.what());
  }
  return p;
}

EnvironmentParams loadEnvironment(const std::string& yaml_path, double plant_rate) {
  std::ifstream in(yaml_path);
  if (!in) throw std::runtime_error("cannot open environment file '" + yaml_path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parseEnvironment(text.str(), yaml_path, plant_rate);
}

}  // namespace hexa_model
