#include "hexa_allocation/effectiveness.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

namespace hexa_allocation {

EffectivenessMatrix effectivenessMatrix(const hexa_model::VehicleParams& params) {
  return effectivenessMatrix(params, Eigen::VectorXd::Ones(params.numRotors()));
}

EffectivenessMatrix effectivenessMatrix(const hexa_model::VehicleParams& params,
                                        const Eigen::VectorXd& efficiency) {
  const int n = params.numRotors();
  if (efficiency.size() != n) {
    throw std::invalid_argument("effectivenessMatrix: efficiency has " +
                                std::to_string(efficiency.size()) + " entries for " +
                                std::to_string(n) + " rotors");
  }
  const double c_t = params.thrust_coefficient;
  const double c_q = params.torque_coefficient;
  EffectivenessMatrix b(kNumAxes, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d r = params.rotors[static_cast<std::size_t>(i)].position();
    const Eigen::Vector3d torque = r.cross(Eigen::Vector3d(0.0, 0.0, c_t));
    b(kThrust, i) = c_t;
    b(kRoll, i) = torque.x();
    b(kPitch, i) = torque.y();
    // The aerodynamic drag torque on the rotor opposes its spin; the motor reacts on the body
    // with the opposite sign of the rotor's angular velocity about +z.
    b(kYaw, i) = -hexa_model::spinSign(params.rotors[static_cast<std::size_t>(i)].spin) * c_q;
    b.col(i) *= efficiency(i);
  }
  return b;
}

Eigen::Vector4d wrenchAuthority(const hexa_model::VehicleParams& params) {
  const double w2 = params.motor.speed_max * params.motor.speed_max;
  const EffectivenessMatrix b = effectivenessMatrix(params) * w2;
  Eigen::Vector4d authority;
  for (int a = 0; a < kNumAxes; ++a) {
    const double up = b.row(a).cwiseMax(0.0).sum();
    const double down = -b.row(a).cwiseMin(0.0).sum();
    authority(a) = std::max(up, down);
  }
  return authority;
}

Eigen::Matrix4d fluFrdWrenchSwap() { return Eigen::Vector4d(1.0, 1.0, -1.0, -1.0).asDiagonal(); }

double fluAngleFromClockwiseAzimuth(double azimuth_clockwise) { return -azimuth_clockwise; }

std::string checkWrenchDemand(const Eigen::Vector4d& demand, const Eigen::Vector4d& authority) {
  if (!demand.allFinite()) return "non-finite value";
  for (int a = 0; a < 4; ++a) {
    if (std::abs(demand(a)) > kAbsurdDemandFactor * authority(a)) {
      std::ostringstream os;
      os << "axis " << a << " demand " << demand(a) << " exceeds " << kAbsurdDemandFactor
         << " x the vehicle's authority " << authority(a);
      return os.str();
    }
  }
  return std::string();
}

EffectivenessMatrix toFrd(const EffectivenessMatrix& b_flu) { return fluFrdWrenchSwap() * b_flu; }

EffectivenessMatrix fromFrd(const EffectivenessMatrix& m_frd) { return fluFrdWrenchSwap() * m_frd; }

}  // namespace hexa_allocation
