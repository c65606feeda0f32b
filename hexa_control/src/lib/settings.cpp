#include "hexa_control/settings.h"

#include <stdexcept>
#include <utility>

#include "hexa_control/registry.h"

namespace hexa_control {

namespace {

using hexa_model::setting_fields::custom;
using hexa_model::setting_fields::flag;
using hexa_model::setting_fields::number;

constexpr const char* kAxes[] = {"roll", "pitch", "yaw"};

// The hover-thrust estimator's live settings (every stage, same cfg names).
template <class S>
void addHoverThrustFields(std::vector<SettingField<S>>& f) {
  f.push_back(
      flag<S>("hover_thrust_estimator", [](S& s) -> bool& { return s.hover_thrust.enabled; }));
  f.push_back(number<S>("hover_thrust_time_constant",
                        [](S& s) -> double& { return s.hover_thrust.time_constant; }));
  f.push_back(
      number<S>("hover_thrust_noise", [](S& s) -> double& { return s.hover_thrust.noise; }));
}

// Fields of the altitude loop, shared by the attitude and rate stages (same cfg names).
template <class S>
void addAltitudeFields(std::vector<SettingField<S>>& f) {
  f.push_back(number<S>("altitude_K_p", [](S& s) -> double& { return s.altitude.kp; }));
  f.push_back(number<S>("altitude_K_i", [](S& s) -> double& { return s.altitude.ki; }));
  f.push_back(number<S>("altitude_K_d", [](S& s) -> double& { return s.altitude.kd; }));
  f.push_back(number<S>("altitude_integral_limit",
                        [](S& s) -> double& { return s.altitude.integral_limit; }));
  f.push_back(number<S>("max_climb_acceleration",
                        [](S& s) -> double& { return s.altitude.max_climb_acceleration; }));
  f.push_back(number<S>("max_descent_acceleration",
                        [](S& s) -> double& { return s.altitude.max_descent_acceleration; }));
  f.push_back(
      number<S>("min_tilt_cosine", [](S& s) -> double& { return s.altitude.min_tilt_cosine; }));
  f.push_back(number<S>("thrust_min", [](S& s) -> double& { return s.altitude.thrust_min; }));
  f.push_back(
      number<S>("thrust_max_fraction", [](S& s) -> double& { return s.thrust_max_fraction; }));
  addHoverThrustFields(f);
}

template <class S>
void addCommonFields(std::vector<SettingField<S>>& f, std::vector<std::string> controllers) {
  f.push_back(custom<S>(
      "controller", [](const S& s) { return s.controller; },
      [](S& s, const SettingValue& v) { s.controller = std::get<std::string>(v); },
      std::move(controllers)));
  f.push_back(number<S>("bumpless_time", [](S& s) -> double& { return s.bumpless_time; }));
}

std::vector<SettingField<AttitudeSettings>> attitudeFields() {
  using S = AttitudeSettings;
  std::vector<SettingField<S>> f;
  addCommonFields(f, attitudeControllerNames());
  const char* di_names[] = {"K_phi", "K_theta", "K_psi"};
  const char* pid_names[] = {"pid_K_phi", "pid_K_theta", "pid_K_psi"};
  for (int a = 0; a < 3; ++a)
    f.push_back(number<S>(di_names[a], [a](S& s) -> double& { return s.di.bandwidth(a); }));
  f.push_back(
      flag<S>("euler_rate_feedforward", [](S& s) -> bool& { return s.di.euler_rate_feedforward; }));
  for (int a = 0; a < 3; ++a)
    f.push_back(number<S>(pid_names[a], [a](S& s) -> double& { return s.pid.k_theta(a); }));
  f.push_back(flag<S>("pid_euler_rate_feedforward",
                      [](S& s) -> bool& { return s.pid.euler_rate_feedforward; }));
  // One set of rate limits serves both laws.
  for (int a = 0; a < 3; ++a) {
    f.push_back(custom<S>((std::string("rate_limit_") + kAxes[a]).c_str(),
                          [a](const S& s) { return s.di.rate_limit(a); },
                          [a](S& s, const SettingValue& v) {
                            s.di.rate_limit(a) = s.pid.rate_limit(a) = std::get<double>(v);
                          }));
  }
  addAltitudeFields(f);
  return f;
}

std::vector<SettingField<RateSettings>> rateFields() {
  using S = RateSettings;
  std::vector<SettingField<S>> f;
  addCommonFields(f, rateControllerNames());
  for (int a = 0; a < 3; ++a) {
    const std::string ax = kAxes[a];
    f.push_back(number<S>(("K_p_" + ax).c_str(), [a](S& s) -> double& { return s.di.kp(a); }));
    f.push_back(number<S>(("K_d_" + ax).c_str(), [a](S& s) -> double& { return s.di.kd(a); }));
    f.push_back(number<S>(("gamma_" + ax).c_str(), [a](S& s) -> double& { return s.di.gamma(a); }));
    f.push_back(number<S>(("v_ad_limit_" + ax).c_str(),
                          [a](S& s) -> double& { return s.di.v_ad_limit(a); }));
    f.push_back(number<S>(("pid_K_p_" + ax).c_str(), [a](S& s) -> double& { return s.pid.kp(a); }));
    f.push_back(number<S>(("pid_K_i_" + ax).c_str(), [a](S& s) -> double& { return s.pid.ki(a); }));
    f.push_back(number<S>(("pid_K_d_" + ax).c_str(), [a](S& s) -> double& { return s.pid.kd(a); }));
    f.push_back(number<S>(("pid_integral_limit_" + ax).c_str(),
                          [a](S& s) -> double& { return s.pid.integral_limit(a); }));
    f.push_back(
        number<S>(("indi_K_p_" + ax).c_str(), [a](S& s) -> double& { return s.indi.kp(a); }));
  }
  f.push_back(
      number<S>("indi_filter_cutoff", [](S& s) -> double& { return s.indi.filter_cutoff; }));
  f.push_back(custom<S>(
      "indi_actuator_feedback",
      [](const S& s) {
        return std::string(
            s.indi.actuator_feedback == IndiActuatorFeedback::kModel ? "model" : "rotor_speeds");
      },
      [](S& s, const SettingValue& v) {
        s.indi.actuator_feedback = std::get<std::string>(v) == "model"
                                       ? IndiActuatorFeedback::kModel
                                       : IndiActuatorFeedback::kRotorSpeeds;
      },
      {"rotor_speeds", "model"}));
  f.push_back(number<S>("derivative_filter",
                        [](S& s) -> double& { return s.di.derivative_filter_time_constant; }));
  f.push_back(flag<S>("gyro_compensation", [](S& s) -> bool& { return s.di.gyro_compensation; }));
  f.push_back(flag<S>("rotor_dynamics", [](S& s) -> bool& { return s.rotor_dynamics; }));
  f.push_back(flag<S>("adaptive", [](S& s) -> bool& { return s.di.adaptive_enabled; }));
  f.push_back(custom<S>(
      "adaptation_law",
      [](const S& s) {
        return std::string(s.di.adaptation_law == AdaptationLaw::kPrinted ? "printed"
                           : s.di.adaptation_law == AdaptationLaw::kL1    ? "l1"
                                                                          : "stable");
      },
      [](S& s, const SettingValue& v) {
        const std::string& law = std::get<std::string>(v);
        s.di.adaptation_law = law == "printed" ? AdaptationLaw::kPrinted
                              : law == "l1"    ? AdaptationLaw::kL1
                                               : AdaptationLaw::kStable;
      },
      {"stable", "printed", "l1"}));
  f.push_back(number<S>("l1_filter_cutoff", [](S& s) -> double& { return s.di.l1_filter_cutoff; }));
  f.push_back(custom<S>(
      "adaptation_error",
      [](const S& s) {
        return std::string(s.di.adaptation_error == AdaptationError::kTrackingError
                               ? "tracking_error"
                               : "reference_model");
      },
      [](S& s, const SettingValue& v) {
        s.di.adaptation_error = std::get<std::string>(v) == "tracking_error"
                                    ? AdaptationError::kTrackingError
                                    : AdaptationError::kReferenceModel;
      },
      {"reference_model", "tracking_error"}));
  // A button: it reads back false once the step that applies it has consumed it.
  f.push_back(flag<S>("reset_adaptive", [](S& s) -> bool& { return s.reset_adaptation; }));
  f.push_back(number<S>("pid_derivative_filter",
                        [](S& s) -> double& { return s.pid.derivative_filter_time_constant; }));
  addAltitudeFields(f);
  return f;
}

std::vector<SettingField<PositionSettings>> positionFields() {
  using S = PositionSettings;
  // The library's "no saturation" is 1e300; the cfg says 0.
  constexpr double kNoLimit = 1e300;
  const auto limit_or_none = [](double v) { return v > 0.0 ? v : kNoLimit; };
  const auto none_as_zero = [](double v) { return v >= kNoLimit ? 0.0 : v; };
  std::vector<SettingField<S>> f;
  addCommonFields(f, {"cascade", "traditional", "rotation_matrix"});
  f.push_back(custom<S>(
      "trajectory", [](const S& s) { return s.trajectory; },
      [](S& s, const SettingValue& v) { s.trajectory = std::get<std::string>(v); },
      {"setpoint", "circle"}));
  f.push_back(flag<S>("rate_feedforward", [](S& s) -> bool& { return s.rate_feedforward; }));
  f.push_back(custom<S>(
      "saturation",
      [](const S& s) {
        return std::string(s.limits.mode == SaturationMode::kPerAxis ? "per_axis" : "sat_gd");
      },
      [](S& s, const SettingValue& v) {
        s.limits.mode = std::get<std::string>(v) == "per_axis"
                            ? SaturationMode::kPerAxis
                            : SaturationMode::kDirectionPreserving;
      },
      {"sat_gd", "per_axis"}));
  // (x, y) share one gain: the "_xy" field writes both and reads x.
  struct Pair {
    const char* xy;
    const char* z;
    Eigen::Vector3d CascadeGains::*cascade;
    Eigen::Vector3d TraditionalPidGains::*traditional;
  };
  const Pair pairs[] = {
      {"position_p_xy", "position_p_z", &CascadeGains::position_p, nullptr},
      {"velocity_p_xy", "velocity_p_z", &CascadeGains::velocity_p, nullptr},
      {"velocity_i_xy", "velocity_i_z", &CascadeGains::velocity_i, nullptr},
      {"velocity_d_xy", "velocity_d_z", &CascadeGains::velocity_d, nullptr},
      {"pd_kp_xy", "pd_kp_z", nullptr, &TraditionalPidGains::kp},
      {"pd_kd_xy", "pd_kd_z", nullptr, &TraditionalPidGains::kd},
  };
  for (const Pair& p : pairs) {
    const auto vec = [p](S& s) -> Eigen::Vector3d& {
      return p.cascade ? s.cascade.*(p.cascade) : s.traditional.*(p.traditional);
    };
    f.push_back(custom<S>(
        p.xy, [vec](const S& s) { return vec(const_cast<S&>(s))(0); },
        [vec](S& s, const SettingValue& v) { vec(s)(0) = vec(s)(1) = std::get<double>(v); }));
    f.push_back(number<S>(p.z, [vec](S& s) -> double& { return vec(s)(2); }));
  }
  f.push_back(
      number<S>("integral_limit", [](S& s) -> double& { return s.cascade.integral_limit; }));
  f.push_back(
      number<S>("derivative_cutoff", [](S& s) -> double& { return s.cascade.derivative_cutoff; }));
  // One switch for both laws that have it.
  f.push_back(custom<S>(
      "tilt_compensation", [](const S& s) { return s.cascade.tilt_compensation; },
      [](S& s, const SettingValue& v) {
        s.cascade.tilt_compensation = s.traditional.tilt_compensation = std::get<bool>(v);
      }));
  f.push_back(number<S>("tilt_limit", [](S& s) -> double& { return s.limits.tilt; }));
  const std::pair<const char*, double PositionLimits::*> limits[] = {
      {"horizontal_velocity_error_limit", &PositionLimits::horizontal_velocity_error},
      {"vertical_velocity_error_limit", &PositionLimits::vertical_velocity_error},
      {"horizontal_acceleration_limit", &PositionLimits::horizontal_acceleration},
      {"vertical_acceleration_limit", &PositionLimits::vertical_acceleration},
  };
  for (const auto& [name, member] : limits) {
    f.push_back(custom<S>(
        name, [m = member, none_as_zero](const S& s) { return none_as_zero(s.limits.*m); },
        [m = member, limit_or_none](S& s, const SettingValue& v) {
          s.limits.*m = limit_or_none(std::get<double>(v));
        }));
  }
  f.push_back(
      number<S>("thrust_min_fraction", [](S& s) -> double& { return s.thrust_min_fraction; }));
  f.push_back(
      number<S>("thrust_max_fraction", [](S& s) -> double& { return s.thrust_max_fraction; }));
  f.push_back(number<S>("circle_radius", [](S& s) -> double& { return s.circle_radius; }));
  f.push_back(number<S>("circle_speed", [](S& s) -> double& { return s.circle_speed; }));
  f.push_back(number<S>("circle_ramp_time", [](S& s) -> double& { return s.circle_ramp_time; }));
  addHoverThrustFields(f);
  return f;
}

}  // namespace

const SettingsCodec<AttitudeSettings>& attitudeSettingsCodec() {
  static const SettingsCodec<AttitudeSettings> codec(attitudeFields());
  return codec;
}

const SettingsCodec<RateSettings>& rateSettingsCodec() {
  static const SettingsCodec<RateSettings> codec(rateFields());
  return codec;
}

const SettingsCodec<PositionSettings>& positionSettingsCodec() {
  static const SettingsCodec<PositionSettings> codec(positionFields());
  return codec;
}

}  // namespace hexa_control
