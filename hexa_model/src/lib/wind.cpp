#include "hexa_model/wind.h"

#include <algorithm>
#include <cmath>

namespace hexa_model {
namespace {
constexpr double kFeet = 0.3048;      // m per ft
constexpr double kMinAirspeed = 1.0;  // m/s

// Two cascaded lags 1/(1 + tau s) at unit stationary variance of the output combination
// y = sqrt(3) z1 + (1 - sqrt(3)) z2 (= (1 + sqrt(3) tau s) / (1 + tau s)^2 applied to the
// input): var(y) = 2 var(z1), so z1 runs at variance 1/2 (README "Environment").
double dryden2(double& z1, double& z2, double a, RandomSource& random) {
  const double z1_old = z1;
  z1 = a * z1 + std::sqrt(0.5 * (1.0 - a * a)) * random.normal();
  z2 = a * z2 + (1.0 - a) * z1_old;
  return std::sqrt(3.0) * z1 + (1.0 - std::sqrt(3.0)) * z2;
}
}  // namespace

DrydenScales drydenLowAltitude(double altitude, double w20) {
  const double h = std::clamp(altitude / kFeet, 10.0, 1000.0);  // ft
  const double base = 0.177 + 0.000823 * h;
  DrydenScales s;
  s.sigma_w = 0.1 * w20;
  s.sigma_u = s.sigma_v = s.sigma_w / std::pow(base, 0.4);
  s.length_w = h * kFeet;
  s.length_u = s.length_v = h / std::pow(base, 1.2) * kFeet;
  return s;
}

DrydenWind::DrydenWind(const WindParams& params) : params_(params), random_(params.seed) {
  const Eigen::Vector3d horizontal(params.mean.x(), params.mean.y(), 0.0);
  const Eigen::Vector3d u =
      horizontal.norm() > 0.0 ? Eigen::Vector3d(horizontal.normalized()) : Eigen::Vector3d::UnitX();
  wind_axes_.col(0) = u;
  wind_axes_.col(1) = Eigen::Vector3d(-u.y(), u.x(), 0.0);  // z x u: across the wind, to the left
  wind_axes_.col(2) = Eigen::Vector3d::UnitZ();
  wind_ = params.mean;
}

const Eigen::Vector3d& DrydenWind::update(double dt, double altitude,
                                          const Eigen::Vector3d& velocity) {
  if (!(params_.turbulence_w20 > 0.0)) return wind_ = params_.mean;
  if (!started_) {  // stationary start (cascade: z2 = z1/2 + n sqrt(var1)/2, its covariance)
    u_ = random_.normal();
    v1_ = std::sqrt(0.5) * random_.normal();
    v2_ = 0.5 * v1_ + 0.5 * std::sqrt(0.5) * random_.normal();
    w1_ = std::sqrt(0.5) * random_.normal();
    w2_ = 0.5 * w1_ + 0.5 * std::sqrt(0.5) * random_.normal();
    started_ = true;
  }
  const DrydenScales s = drydenLowAltitude(std::max(altitude, 0.0), params_.turbulence_w20);
  const double airspeed = std::max((velocity - params_.mean).norm(), kMinAirspeed);
  const double a_u = std::exp(-dt * airspeed / s.length_u);
  u_ = a_u * u_ + std::sqrt(1.0 - a_u * a_u) * random_.normal();
  const double v = dryden2(v1_, v2_, std::exp(-dt * airspeed / s.length_v), random_);
  const double w = dryden2(w1_, w2_, std::exp(-dt * airspeed / s.length_w), random_);
  wind_ = params_.mean + wind_axes_ * Eigen::Vector3d(s.sigma_u * u_, s.sigma_v * v, s.sigma_w * w);
  return wind_;
}

}  // namespace hexa_model
