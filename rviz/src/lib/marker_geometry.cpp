#include "hexa_rviz/marker_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hexa_rviz {

namespace {

Rgba mix(const Rgba& a, const Rgba& b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t,
          a.a + (b.a - a.a) * t};
}

}  // namespace

Rgba rotorColour(double omega, RotorCondition condition, double speed_min, double speed_max) {
  if (condition == RotorCondition::kFailed) return colours::kFailed;
  if (condition == RotorCondition::kSaturated) return colours::kSaturated;
  double s = 0.0;
  if (std::isfinite(omega) && speed_max > speed_min) {
    s = std::clamp((omega - speed_min) / (speed_max - speed_min), 0.0, 1.0);
  }
  return s < 0.5 ? mix(colours::kSpeedLow, colours::kSpeedMid, 2.0 * s)
                 : mix(colours::kSpeedMid, colours::kSpeedHigh, 2.0 * s - 1.0);
}

Eigen::Quaterniond quaternionFromEuler(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

double VehicleGeometry::defaultThrustArrowScale(const hexa_model::VehicleParams& params) {
  params.validate();
  double arm_sum = 0.0;
  for (const auto& r : params.rotors) arm_sum += r.arm;
  const double mean_arm = arm_sum / params.numRotors();
  const double hover_thrust_per_rotor = params.mass * params.gravity / params.numRotors();
  return mean_arm / hover_thrust_per_rotor;
}

VehicleGeometry::VehicleGeometry(const hexa_model::VehicleParams& params,
                                 double thrust_arrow_scale) {
  params.validate();
  if (!(std::isfinite(thrust_arrow_scale) && thrust_arrow_scale > 0.0)) {
    throw std::invalid_argument("thrust_arrow_scale must be a positive number of m/N, got " +
                                std::to_string(thrust_arrow_scale));
  }
  thrust_arrow_scale_ = thrust_arrow_scale;
  thrust_coefficient_ = params.thrust_coefficient;
  speed_min_ = params.motor.speed_min;
  speed_max_ = params.motor.speed_max;
  double arm_sum = 0.0;
  for (const auto& r : params.rotors) {
    hubs_body_.push_back(r.position());
    arm_angles_.push_back(r.angle);
    arm_lengths_.push_back(r.arm);
    arm_sum += r.arm;
  }
  mean_arm_ = arm_sum / static_cast<double>(hubs_body_.size());
  // Discs as large as possible without touching a neighbour (and never wider than the arm).
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hubs_body_.size(); ++i) {
    for (std::size_t j = i + 1; j < hubs_body_.size(); ++j) {
      closest = std::min(closest, (hubs_body_[i] - hubs_body_[j]).norm());
    }
  }
  rotor_radius_ = std::min(0.45 * closest, 0.8 * mean_arm_);
}

VehicleVisual VehicleGeometry::compute(const Eigen::Vector3d& position,
                                       const Eigen::Quaterniond& orientation,
                                       const Eigen::VectorXd& omega,
                                       const RotorHealth& health) const {
  const int n = numRotors();
  auto requireSize = [n](std::size_t size, bool may_be_empty, const char* what) {
    if ((may_be_empty && size == 0) || static_cast<int>(size) == n) return;
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(size) +
                                " entries, the vehicle has " + std::to_string(n) + " rotors");
  };
  requireSize(static_cast<std::size_t>(omega.size()), false, "rotor speed vector");
  requireSize(health.saturated.size(), true, "rotor_saturated");
  requireSize(health.efficiency.size(), true, "rotor_efficiency");

  VehicleVisual v;
  v.position = position;
  v.orientation = orientation.normalized();
  const Eigen::Matrix3d R = v.orientation.toRotationMatrix();
  const Eigen::Vector3d thrust_axis = R.col(2);  // body +z in world: rotors push along it
  for (int i = 0; i < n; ++i) {
    v.arm_centres.push_back(position + R * (0.5 * hubs_body_[i]));
    v.arm_orientations.push_back(v.orientation *
                                 Eigen::AngleAxisd(arm_angles_[i], Eigen::Vector3d::UnitZ()));
    RotorVisual r;
    r.hub = position + R * hubs_body_[i];
    const double efficiency = health.efficiency.empty() ? 1.0 : health.efficiency[i];
    if (efficiency <= 0.0) {
      r.condition = RotorCondition::kFailed;
    } else if (!health.saturated.empty() && health.saturated[i]) {
      r.condition = RotorCondition::kSaturated;
    }
    const double w = std::isfinite(omega[i]) ? omega[i] : 0.0;
    r.thrust = std::clamp(efficiency, 0.0, 1.0) * thrust_coefficient_ * w * w;
    r.thrust_tip = r.hub + thrust_arrow_scale_ * r.thrust * thrust_axis;
    r.colour = rotorColour(omega[i], r.condition, speed_min_, speed_max_);
    v.rotors.push_back(r);
  }
  return v;
}

std::vector<Eigen::Vector3d> VehicleGeometry::ghostLines(
    const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) const {
  const Eigen::Matrix3d R = orientation.normalized().toRotationMatrix();
  std::vector<Eigen::Vector3d> lines;
  for (const auto& hub : hubs_body_) {
    lines.push_back(position);
    lines.push_back(position + R * hub);
  }
  lines.push_back(position);
  lines.push_back(position + R * Eigen::Vector3d(mean_arm_, 0.0, 0.0));
  return lines;
}

Trail::Trail(std::size_t capacity, double period) : buffer_(capacity), period_(period) {
  if (capacity < 2) throw std::invalid_argument("trail capacity must be at least 2 points");
  if (!(std::isfinite(period) && period >= 0.0)) {
    throw std::invalid_argument("trail period must be a number of seconds >= 0");
  }
}

bool Trail::offer(double time, const Eigen::Vector3d& p) {
  if (!std::isfinite(time) || !p.allFinite()) return false;
  if (has_last_ && time < last_time_) clear();
  if (has_last_ && time - last_time_ < period_) return false;
  buffer_[head_] = p;
  head_ = (head_ + 1) % buffer_.size();
  size_ = std::min(size_ + 1, buffer_.size());
  last_time_ = time;
  has_last_ = true;
  return true;
}

void Trail::clear() {
  head_ = 0;
  size_ = 0;
  has_last_ = false;
}

std::vector<Eigen::Vector3d> Trail::points() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(size_);
  const std::size_t start = (head_ + buffer_.size() - size_) % buffer_.size();
  for (std::size_t k = 0; k < size_; ++k) out.push_back(buffer_[(start + k) % buffer_.size()]);
  return out;
}

}  // namespace hexa_rviz
