#include "hexa_control/attitude_di.h"

#include <hexa_model/rotation.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hexa_control {

Eigen::Vector3d eulerError(const Eigen::Vector3d& euler_cmd, const Eigen::Vector3d& euler) {
  Eigen::Vector3d e = euler_cmd - euler;
  e(kYaw) = hexa_model::wrapAngle(e(kYaw));
  return e;
}

Eigen::Matrix3d eulerRatesFromBodyRates(double roll, double pitch) {
  const double sp = std::sin(roll), cp = std::cos(roll);
  const double tt = std::tan(pitch), ct = std::cos(pitch);
  Eigen::Matrix3d r;
  r << 1.0, sp * tt, cp * tt,  //
      0.0, cp, -sp,            //
      0.0, sp / ct, cp / ct;
  return r;
}

Eigen::Matrix3d bodyRatesFromEulerRates(double roll, double pitch) {
  const double sp = std::sin(roll), cp = std::cos(roll);
  const double st = std::sin(pitch), ct = std::cos(pitch);
  Eigen::Matrix3d w;
  w << 1.0, 0.0, -st,    //
      0.0, cp, ct * sp,  //
      0.0, -sp, ct * cp;
  return w;
}

namespace {
void checkPositive(const Eigen::Vector3d& v, const char* what) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(v(i)) || v(i) <= 0.0)
      throw std::invalid_argument(std::string("AttitudeDi: ") + what + " must be finite and > 0");
}
}  // namespace

AttitudeDi::AttitudeDi(const AttitudeDiGains& gains) { setGains(gains); }

void AttitudeDi::setGains(const AttitudeDiGains& gains) {
  checkPositive(gains.bandwidth, "bandwidth");
  checkPositive(gains.rate_limit, "rate_limit");
  gains_ = gains;
}

AttitudeOutput AttitudeDi::update(const AttitudeInput& in, double /*dt*/) {
  AttitudeOutput out;
  out.euler_error = eulerError(in.euler_cmd, in.euler);
  // eq. (14) with F1 = 0, G1 = R_omega: omega_c = R_omega^-1 (r_dot + K1 e1)  (eq. 17 + r_dot).
  Eigen::Vector3d euler_rate = gains_.bandwidth.cwiseProduct(out.euler_error);
  if (gains_.euler_rate_feedforward) euler_rate += in.euler_rate_cmd;
  out.rate_cmd = bodyRatesFromEulerRates(in.euler(kRoll), in.euler(kPitch)) * euler_rate;
  for (int i = 0; i < 3; ++i) {
    const double limited = std::clamp(out.rate_cmd(i), -gains_.rate_limit(i), gains_.rate_limit(i));
    out.rate_limited[i] = limited != out.rate_cmd(i);
    out.rate_cmd(i) = limited;
  }
  return out;
}

}  // namespace hexa_control
