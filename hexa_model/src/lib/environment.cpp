#include "hexa_model/environment.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hexa_model {
namespace {

void require(bool ok, const std::string& key, const std::string& why) {
  if (!ok) throw std::invalid_argument("'" + key + "' " + why);
}

void nonNegative(double value, const std::string& key, double max, const char* unit) {
  char bound[64];
  std::snprintf(bound, sizeof bound, "must be in [0, %g] %s", max, unit);
  require(std::isfinite(value) && value >= 0.0 && value <= max, key, bound);
}

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char text[160];
  std::snprintf(text, sizeof text, fmt, a, b, c);
  return text;
}

}  // namespace

bool SensorParams::active() const {
  return gyro_noise > 0.0 || gyro_bias > 0.0 || gyro_bias_walk > 0.0 || attitude_noise > 0.0 ||
         position_noise > 0.0 || velocity_noise > 0.0 || acceleration_noise > 0.0 ||
         delay_steps > 0 || estimate_rate > 0.0;
}

void EnvironmentParams::validate(double plant_rate) const {
  // Bounds: far beyond anything physical for a small multirotor, so that a typo (a speed in
  // km/h, a noise in degrees) is refused rather than flown.
  require(wind.mean.allFinite() && wind.mean.norm() <= 50.0, "wind/mean",
          "must be 3 finite numbers with a norm of at most 50 m/s");
  nonNegative(wind.turbulence_w20, "wind/turbulence_w20", 50.0, "m/s");
  nonNegative(battery.drain_rate, "battery/drain_rate", 0.1, "1/s");
  nonNegative(sensors.gyro_noise, "sensors/gyro_noise", 1.0, "rad/s");
  nonNegative(sensors.gyro_bias, "sensors/gyro_bias", 1.0, "rad/s");
  nonNegative(sensors.gyro_bias_walk, "sensors/gyro_bias_walk", 1.0, "rad/s/sqrt(s)");
  nonNegative(sensors.attitude_noise, "sensors/attitude_noise", 0.5, "rad");
  nonNegative(sensors.position_noise, "sensors/position_noise", 10.0, "m");
  nonNegative(sensors.velocity_noise, "sensors/velocity_noise", 10.0, "m/s");
  nonNegative(sensors.acceleration_noise, "sensors/acceleration_noise", 50.0, "m/s^2");
  require(sensors.delay_steps >= 0 && sensors.delay_steps <= 1000, "sensors/delay_steps",
          "must be an integer in [0, 1000] steps");
  require(std::isfinite(sensors.estimate_rate) && sensors.estimate_rate >= 0.0 &&
              sensors.estimate_rate <= plant_rate,
          "sensors/estimate_rate",
          format("must be 0 (every step) or in (0, %g] Hz, the plant rate", plant_rate));
}

std::string EnvironmentParams::describe() const {
  if (!active()) return "nominal (no wind, battery or sensor model)";
  std::string text;
  auto add = [&text](const std::string& part) { text += (text.empty() ? "" : "; ") + part; };
  if (wind.active()) {
    std::string w =
        format("wind %.2f m/s mean (%.2f, %.2f", wind.mean.norm(), wind.mean.x(), wind.mean.y());
    w += format(", %.2f)", wind.mean.z());
    if (wind.turbulence_w20 > 0.0)
      w += format(" + Dryden W20 %.2f m/s (seed %.0f)", wind.turbulence_w20,
                  static_cast<double>(wind.seed));
    add(w);
  }
  if (battery.active()) add(format("battery drain %.4g/s", battery.drain_rate));
  if (sensors.active()) {
    const SensorParams& s = sensors;
    std::string t = "sensors (seed " + std::to_string(s.seed) + "):";
    if (s.gyro_noise > 0.0) t += format(" gyro noise %.3g rad/s", s.gyro_noise);
    if (s.gyro_bias > 0.0) t += format(" bias %.3g rad/s", s.gyro_bias);
    if (s.gyro_bias_walk > 0.0) t += format(" walk %.3g rad/s/sqrt(s)", s.gyro_bias_walk);
    if (s.attitude_noise > 0.0) t += format(" attitude %.3g rad", s.attitude_noise);
    if (s.position_noise > 0.0) t += format(" position %.3g m", s.position_noise);
    if (s.velocity_noise > 0.0) t += format(" velocity %.3g m/s", s.velocity_noise);
    if (s.acceleration_noise > 0.0) t += format(" acceleration %.3g m/s^2", s.acceleration_noise);
    if (s.delay_steps > 0) t += " delay " + std::to_string(s.delay_steps) + " steps";
    if (s.estimate_rate > 0.0) t += format(" estimate %.4g Hz", s.estimate_rate);
    add(t);
  }
  return text;
}

}  // namespace hexa_model
