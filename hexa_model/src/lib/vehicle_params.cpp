#include "hexa_model/vehicle_params.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace hexa_model {

Eigen::Vector3d RotorGeometry::position() const {
  return {arm * std::cos(angle), arm * std::sin(angle), 0.0};
}

namespace {

void require(bool ok, const std::string& vehicle, const std::string& what) {
  if (!ok) throw std::invalid_argument("vehicle '" + vehicle + "': " + what);
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }
bool nonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

void VehicleParams::validate() const {
  const std::string& n = name.empty() ? std::string("<unnamed>") : name;
  require(positive(mass), n, "mass must be a positive number of kg");
  require(positive(gravity), n, "gravity must be a positive number of m/s^2");
  require(inertia.allFinite(), n, "inertia has missing entries");
  require((inertia - inertia.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * inertia.norm(), n,
          "inertia must be symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  require(eig.eigenvalues().minCoeff() > 0.0, n, "inertia must be positive definite");
  require(nonNegative(rotor_inertia), n, "rotor_inertia must be >= 0 kg m^2");
  require(positive(thrust_coefficient), n, "thrust_coefficient must be > 0");
  require(nonNegative(torque_coefficient), n, "torque_coefficient must be >= 0");
  require(linear_drag.allFinite() && linear_drag.minCoeff() >= 0.0, n,
          "linear_drag must be three numbers >= 0");
  require(angular_drag.allFinite() && angular_drag.minCoeff() >= 0.0, n,
          "angular_drag must be three numbers >= 0");
  require(rotors.size() >= 4, n, "at least 4 rotors are needed");
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    const std::string r = "rotor " + std::to_string(i + 1) + ": ";
    require(std::isfinite(rotors[i].angle), n, r + "angle missing");
    require(positive(rotors[i].arm), n, r + "arm must be > 0 m");
  }
  require(positive(motor.time_constant), n, "motor.time_constant must be > 0 s");
  require(positive(motor.gain), n, "motor.gain must be > 0 rad/s");
  require(std::isfinite(motor.bias), n, "motor.bias missing");
  require(positive(motor.speed_min), n, "motor.speed_min must be > 0 rad/s");
  require(std::isfinite(motor.speed_max) && motor.speed_max > motor.speed_min, n,
          "motor.speed_max must exceed motor.speed_min");
  require(motor.speed_max <= motor.gain + motor.bias + 1e-9, n,
          "motor.speed_max is above what full throttle reaches (gain + bias)");
  const double hover_speed =
      std::sqrt(mass * gravity / (thrust_coefficient * static_cast<double>(rotors.size())));
  require(hover_speed < motor.speed_max, n,
          "cannot hover: hover rotor speed " + std::to_string(hover_speed) +
              " rad/s is not below motor.speed_max");
}

}  // namespace hexa_model
