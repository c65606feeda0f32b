// The gtest check that a stage's cfg and its settings table (hexa_model/settings_codec.h) agree:
// every .cfg field is mapped to the settings both ways, one field at a time, and the .cfg
// defaults are the library's defaults. A drift between a .cfg file and its gains struct would
// make `dynparam get` and the code disagree about what "default" means. Used by the cfg tests of
// hexa_control and hexa_allocation; no ROS master needed (the generated Config descriptions are
// static data). Include only from a gtest.
#pragma once

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "hexa_model/ros/config_codec.h"
#include "hexa_model/settings_codec.h"

namespace hexa_model {
namespace testing {

// The values of a cfg enum (a string field's edit_method, the Python literal the cfg generator
// writes: {'enum': [{'name': ..., 'value': 'x', ...}, ...], ...}); empty without an enum.
inline std::set<std::string> cfgEnumValues(const std::string& edit_method) {
  std::set<std::string> values;
  const std::string key = "'value': '";
  for (std::size_t at = edit_method.find(key); at != std::string::npos;
       at = edit_method.find(key, at)) {
    at += key.size();
    const std::size_t end = edit_method.find('\'', at);
    if (end == std::string::npos) break;
    values.insert(edit_method.substr(at, end - at));
    at = end;
  }
  return values;
}

// `buttons`: one-shot bool fields that reach the settings but always read back false.
template <class Config, class Settings>
void expectEveryFieldMappedBothWays(const SettingsCodec<Settings>& codec,
                                    const std::set<std::string>& buttons = {}) {
  // The same names on both sides.
  std::set<std::string> cfg_names, table_names;
  for (const auto& d : Config::__getParamDescriptions__()) cfg_names.insert(d->name);
  for (const auto& f : codec.fields()) table_names.insert(f.name);
  EXPECT_EQ(cfg_names, table_names);

  const Config defaults = Config::__getDefault__();
  const Config lo = Config::__getMin__(), hi = Config::__getMax__();
  dynamic_reconfigure::Config dmsg, lomsg, himsg;
  defaults.__toMessage__(dmsg);
  lo.__toMessage__(lomsg);
  hi.__toMessage__(himsg);

  // Defaults: the cfg's default is the default-constructed settings' value, inside the bounds.
  const auto library = codec.encode(Settings());
  for (const auto& d : dmsg.doubles) {
    EXPECT_EQ(std::get<double>(library.at(d.name)), d.value) << d.name;
  }
  for (std::size_t i = 0; i < dmsg.doubles.size(); ++i) {
    EXPECT_GE(dmsg.doubles[i].value, lomsg.doubles[i].value) << dmsg.doubles[i].name;
    EXPECT_LE(dmsg.doubles[i].value, himsg.doubles[i].value) << dmsg.doubles[i].name;
  }
  for (const auto& b : dmsg.bools) {
    EXPECT_EQ(std::get<bool>(library.at(b.name)), static_cast<bool>(b.value)) << b.name;
  }
  for (const auto& s : dmsg.strs) {
    EXPECT_EQ(std::get<std::string>(library.at(s.name)), s.value) << s.name;
  }

  // Both ways, one field at a time: a changed cfg value reaches the settings (decoded settings
  // differ from the defaults' in that field and only there) and comes back unchanged.
  const auto roundTrip = [&](const Config& c) {
    Config back = defaults;
    configFromSettings(settingsFromConfig(c, codec), codec, back);
    return back;
  };
  const auto defaultSettings = codec.encode(settingsFromConfig(defaults, codec));
  const auto check = [&](Config changed, const std::string& name) {
    const auto decoded = codec.encode(settingsFromConfig(changed, codec));
    for (const auto& [field, value] : decoded) {
      if (field == name)
        EXPECT_NE(value, defaultSettings.at(field)) << name << " did not reach the settings";
      else
        EXPECT_EQ(value, defaultSettings.at(field)) << "changing " << name << " changed " << field;
    }
    dynamic_reconfigure::Config a, b;
    changed.__toMessage__(a);
    roundTrip(changed).__toMessage__(b);
    EXPECT_EQ(a, b) << name << " did not come back";
  };
  for (std::size_t i = 0; i < dmsg.doubles.size(); ++i) {
    dynamic_reconfigure::Config m = dmsg;
    // A value inside the bounds and different from the default.
    const double l = lomsg.doubles[i].value, h = himsg.doubles[i].value;
    m.doubles[i].value = m.doubles[i].value == 0.5 * (l + h) ? 0.25 * l + 0.75 * h : 0.5 * (l + h);
    Config c = defaults;
    ASSERT_TRUE(c.__fromMessage__(m));
    check(c, m.doubles[i].name);
  }
  for (std::size_t i = 0; i < dmsg.bools.size(); ++i) {
    dynamic_reconfigure::Config m = dmsg;
    m.bools[i].value = !m.bools[i].value;
    Config c = defaults;
    ASSERT_TRUE(c.__fromMessage__(m));
    if (buttons.count(m.bools[i].name)) {
      // A button: it reaches the settings, but always reads back false.
      EXPECT_TRUE(std::get<bool>(codec.encode(settingsFromConfig(c, codec)).at(m.bools[i].name)));
      continue;
    }
    check(c, m.bools[i].name);
  }
  for (std::size_t i = 0; i < dmsg.strs.size(); ++i) {
    const SettingField<Settings>* f = codec.find(dmsg.strs[i].name);
    ASSERT_TRUE(f);
    ASSERT_GE(f->choices.size(), 2u) << f->name;
    // The cfg's enum (what dynparam and its clients offer) is exactly the table's choices.
    for (const auto& d : Config::__getParamDescriptions__()) {
      if (d->name == f->name)
        EXPECT_EQ(cfgEnumValues(d->edit_method),
                  std::set<std::string>(f->choices.begin(), f->choices.end()))
            << f->name << ": the cfg enum and the settings table's choices differ";
    }
    for (const std::string& choice : f->choices) {
      if (choice == dmsg.strs[i].value) continue;
      dynamic_reconfigure::Config m = dmsg;
      m.strs[i].value = choice;
      Config c = defaults;
      ASSERT_TRUE(c.__fromMessage__(m));
      check(c, f->name);
    }
    // Anything else is refused with the field's name.
    dynamic_reconfigure::Config m = dmsg;
    m.strs[i].value = "no_such_choice";
    Config c = defaults;
    ASSERT_TRUE(c.__fromMessage__(m));
    EXPECT_THROW(settingsFromConfig(c, codec), std::invalid_argument) << f->name;
  }
}

}  // namespace testing
}  // namespace hexa_model
