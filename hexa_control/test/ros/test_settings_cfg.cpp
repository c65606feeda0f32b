// Every field of cfg/Attitude.cfg, cfg/Rate.cfg and cfg/Position.cfg is mapped to the stage's
// settings both ways by its table (hexa_control/settings.h), and the cfg defaults are the
// library's documented defaults (README "Live tuning"): a drift between the .cfg files and the
// gains structs would make `dynparam get` and the code disagree about what "default" means.
// No ROS master needed (the generated Config descriptions are static data).
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "hexa_control/AttitudeConfig.h"
#include "hexa_control/PositionConfig.h"
#include "hexa_control/RateConfig.h"
#include "hexa_control/ros/config_codec.h"
#include "hexa_control/settings.h"

using namespace hexa_control;

namespace {

template <class Config, class Settings>
void expectEveryFieldMappedBothWays(const SettingsCodec<Settings>& codec) {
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
    if (m.bools[i].name == "reset_adaptive") {
      // A button: it reaches the settings, but always reads back false.
      EXPECT_TRUE(std::get<bool>(codec.encode(settingsFromConfig(c, codec)).at("reset_adaptive")));
      continue;
    }
    check(c, m.bools[i].name);
  }
  for (std::size_t i = 0; i < dmsg.strs.size(); ++i) {
    const SettingField<Settings>* f = codec.find(dmsg.strs[i].name);
    ASSERT_TRUE(f);
    ASSERT_GE(f->choices.size(), 2u) << f->name;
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

}  // namespace

TEST(SettingsCfg, RateFieldsMappedBothWays) {
  expectEveryFieldMappedBothWays<RateConfig>(rateSettingsCodec());
}

TEST(SettingsCfg, AttitudeFieldsMappedBothWays) {
  expectEveryFieldMappedBothWays<AttitudeConfig>(attitudeSettingsCodec());
  // One set of rate limits serves both laws: their library defaults must agree.
  EXPECT_EQ(AttitudeDiGains().rate_limit, EulerPidAttitudeGains().rate_limit);
}

TEST(SettingsCfg, PositionFieldsMappedBothWays) {
  expectEveryFieldMappedBothWays<PositionConfig>(positionSettingsCodec());
  // One tilt_compensation switch serves both laws.
  EXPECT_EQ(CascadeGains().tilt_compensation, TraditionalPidGains().tilt_compensation);
  // (x, y) share one gain in the cfg: the library defaults must be equal in x and y.
  EXPECT_EQ(CascadeGains().position_p(0), CascadeGains().position_p(1));
  EXPECT_EQ(TraditionalPidGains().kd(0), TraditionalPidGains().kd(1));
}

TEST(SettingsCodec, TextValuesAndRefusals) {
  const auto& codec = rateSettingsCodec();
  RateSettings s;
  codec.setFromText(s, "K_p_yaw", "12.5");
  codec.setFromText(s, "adaptive", "false");
  codec.setFromText(s, "adaptation_law", "printed");
  EXPECT_EQ(s.di.kp(2), 12.5);
  EXPECT_FALSE(s.di.adaptive_enabled);
  EXPECT_EQ(s.di.adaptation_law, AdaptationLaw::kPrinted);
  EXPECT_THROW(codec.setFromText(s, "K_p_yaw", "fast"), std::invalid_argument);
  EXPECT_THROW(codec.setFromText(s, "adaptive", "maybe"), std::invalid_argument);
  EXPECT_THROW(codec.setFromText(s, "no_such_gain", "1"), std::invalid_argument);
  EXPECT_THROW(codec.set(s, "K_p_yaw", true), std::invalid_argument);  // wrong kind
  EXPECT_THROW(codec.set(s, "controller", std::string("lqr")), std::invalid_argument);
  EXPECT_THROW(codec.set(s, "indi_actuator_feedback", std::string("guess")), std::invalid_argument);
  EXPECT_EQ(toText(SettingValue(0.1)), "0.10000000000000001");
}
