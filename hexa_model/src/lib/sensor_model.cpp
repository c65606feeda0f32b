#include "hexa_model/sensor_model.h"

#include <algorithm>
#include <cmath>

#include "hexa_model/rotation.h"

namespace hexa_model {

StateMeasurement trueMeasurement(const MultirotorPlant& plant, bool with_throttle) {
  const PlantState& s = plant.state();
  StateMeasurement m;
  m.step = s.step;
  m.time = s.time;
  m.position = s.position;
  m.velocity = s.velocity;
  m.velocity_body = s.velocityBody();
  m.acceleration = plant.accelerationWorld();
  m.orientation = s.orientation;
  m.euler = s.eulerZYX();
  m.angular_velocity = s.angular_velocity;
  m.rotor_speeds = s.rotor_speeds;
  if (with_throttle) m.throttle = plant.throttle();
  m.on_ground = s.on_ground;
  return m;
}

SensorModel::SensorModel(const SensorParams& params, double dt)
    : params_(params), dt_(dt), random_(params.seed) {
  if (params.estimate_rate > 0.0)
    hold_steps_ =
        static_cast<std::uint64_t>(std::max(1.0, std::round(1.0 / (dt * params.estimate_rate))));
  if (params.gyro_bias > 0.0)
    for (int i = 0; i < 3; ++i) bias_[i] = params.gyro_bias * random_.normal();
}

StateMeasurement SensorModel::corrupt(const StateMeasurement& truth) {
  auto noise = [this](double sigma) {
    if (!(sigma > 0.0)) return Eigen::Vector3d::Zero().eval();
    Eigen::Vector3d n;
    for (int i = 0; i < 3; ++i) n[i] = sigma * random_.normal();
    return n;
  };
  StateMeasurement m = truth;
  if (params_.gyro_bias_walk > 0.0) bias_ += noise(params_.gyro_bias_walk * std::sqrt(dt_));
  m.angular_velocity = truth.angular_velocity + bias_ + noise(params_.gyro_noise);
  if (params_.attitude_noise > 0.0) {
    const Eigen::Vector3d tilt = noise(params_.attitude_noise);
    const double angle = tilt.norm();
    const Eigen::Quaterniond error =
        angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, tilt / angle))
                    : Eigen::Quaterniond::Identity();
    m.orientation = (truth.orientation * error).normalized();
    m.euler = eulerZYXFromQuaternion(m.orientation);
  }
  m.position = truth.position + noise(params_.position_noise);
  m.velocity = truth.velocity + noise(params_.velocity_noise);
  m.acceleration = truth.acceleration + noise(params_.acceleration_noise);
  m.velocity_body = m.orientation.conjugate() * m.velocity;
  return m;
}

const StateMeasurement& SensorModel::measure(const StateMeasurement& truth) {
  if (have_out_ && truth.step == out_.step) return out_;
  // The sensors measure every step (the bias walks, the delay line moves); the estimate is new
  // on every hold_steps-th step (and the first), held between.
  const bool sample = !have_out_ || truth.step % hold_steps_ == 0;
  delayed_.push_back(corrupt(truth));
  while (delayed_.size() > static_cast<std::size_t>(params_.delay_steps) + 1) delayed_.pop_front();
  if (sample) out_ = delayed_.front();  // step k - delay (the oldest kept; step 0's before that)
  out_.step = truth.step;
  out_.time = truth.time;
  // What the motor controller measures and the contact flag are the plant's, now.
  out_.rotor_speeds = truth.rotor_speeds;
  out_.throttle = truth.throttle;
  out_.on_ground = truth.on_ground;
  have_out_ = true;
  return out_;
}

}  // namespace hexa_model
