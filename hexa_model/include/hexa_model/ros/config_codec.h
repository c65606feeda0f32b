// dynamic_reconfigure Config <-> stage settings through the stage's field table
// (hexa_model/settings_codec.h).
// The generated Config is turned into its dynamic_reconfigure/Config message (name -> value
// lists) and every entry goes through the table, so no field is written out here. A cfg field
// without a table entry throws (std::invalid_argument), and the cfg round-trip test
// (hexa_model/testing/cfg_round_trip.h, run by every package with such a table) proves every
// field is mapped both ways.
#pragma once

#include <stdexcept>
#include <string>

#include <dynamic_reconfigure/Config.h>

#include "hexa_model/settings_codec.h"

namespace hexa_model {

// `base` with every field of `config` written through `codec`.
template <class Config, class Settings>
Settings settingsFromConfig(const Config& config, const SettingsCodec<Settings>& codec,
                            Settings base = {}) {
  dynamic_reconfigure::Config msg;
  config.__toMessage__(msg);
  if (!msg.ints.empty())
    throw std::invalid_argument("int_t field '" + msg.ints.front().name + "' has no settings kind");
  for (const auto& d : msg.doubles) codec.set(base, d.name, d.value);
  for (const auto& b : msg.bools) codec.set(base, b.name, static_cast<bool>(b.value));
  for (const auto& s : msg.strs) codec.set(base, s.name, s.value);
  return base;
}

// Writes every field of `config` from `settings` (what `dynparam get` then shows).
template <class Config, class Settings>
void configFromSettings(const Settings& settings, const SettingsCodec<Settings>& codec,
                        Config& config) {
  dynamic_reconfigure::Config msg;
  config.__toMessage__(msg);
  const auto value = [&](const std::string& name) {
    const SettingField<Settings>* f = codec.find(name);
    if (!f) throw std::invalid_argument("cfg field '" + name + "' is not in the settings table");
    return f->get(settings);
  };
  for (auto& d : msg.doubles) d.value = std::get<double>(value(d.name));
  for (auto& b : msg.bools) b.value = std::get<bool>(value(b.name));
  for (auto& s : msg.strs) s.value = std::get<std::string>(value(s.name));
  config.__fromMessage__(msg);
}

}  // namespace hexa_model
