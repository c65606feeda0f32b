#include "hexa_allocation/stage_settings.h"

#include <vector>

namespace hexa_allocation {

namespace {

using hexa_model::SettingField;
using hexa_model::SettingValue;
using hexa_model::setting_fields::custom;
using hexa_model::setting_fields::flag;
using hexa_model::setting_fields::number;

std::vector<SettingField<AllocationSettings>> allocationFields() {
  using S = AllocationSettings;
  std::vector<SettingField<S>> f;
  f.push_back(custom<S>(
      "strategy", [](const S& s) -> SettingValue { return s.strategy; },
      [](S& s, const SettingValue& v) { s.strategy = std::get<std::string>(v); },
      allocatorStrategies()));
  f.push_back(number<S>("yaw_margin", [](S& s) -> double& { return s.yaw_margin; }));
  return f;
}

std::vector<SettingField<MotorControllerSettings>> motorControllerFields() {
  using S = MotorControllerSettings;
  std::vector<SettingField<S>> f;
  f.push_back(custom<S>(
      "mode", [](const S& s) -> SettingValue { return toString(s.mode); },
      [](S& s, const SettingValue& v) {
        s.mode = motorControlModeFromString(std::get<std::string>(v));
      },
      {toString(MotorControlMode::kClosedLoopPid), toString(MotorControlMode::kOpenLoop)}));
  f.push_back(number<S>("kp", [](S& s) -> double& { return s.gains.kp; }));
  f.push_back(number<S>("ki", [](S& s) -> double& { return s.gains.ki; }));
  f.push_back(number<S>("kd", [](S& s) -> double& { return s.gains.kd; }));
  f.push_back(
      number<S>("derivative_filter", [](S& s) -> double& { return s.gains.derivative_filter; }));
  f.push_back(flag<S>("feedforward", [](S& s) -> bool& { return s.gains.feedforward; }));
  f.push_back(flag<S>("reference_model", [](S& s) -> bool& { return s.gains.reference_model; }));
  return f;
}

}  // namespace

const hexa_model::SettingsCodec<AllocationSettings>& allocationSettingsCodec() {
  static const hexa_model::SettingsCodec<AllocationSettings> codec(allocationFields());
  return codec;
}

const hexa_model::SettingsCodec<MotorControllerSettings>& motorControllerSettingsCodec() {
  static const hexa_model::SettingsCodec<MotorControllerSettings> codec(motorControllerFields());
  return codec;
}

}  // namespace hexa_allocation
