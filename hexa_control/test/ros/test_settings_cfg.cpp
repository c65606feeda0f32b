// Every field of cfg/Attitude.cfg, cfg/Rate.cfg and cfg/Position.cfg is mapped to the stage's
// settings both ways by its table (hexa_control/settings.h), and the cfg defaults are the
// library's documented defaults (README "Live tuning"): a drift between the .cfg files and the
// gains structs would make `dynparam get` and the code disagree about what "default" means.
// No ROS master needed (the generated Config descriptions are static data).
#include <string>

#include <gtest/gtest.h>

#include "hexa_control/AttitudeConfig.h"
#include "hexa_control/PositionConfig.h"
#include "hexa_control/RateConfig.h"
#include "hexa_control/settings.h"
#include "hexa_model/testing/cfg_round_trip.h"

using namespace hexa_control;
using hexa_model::configFromSettings;
using hexa_model::settingsFromConfig;
using hexa_model::testing::expectEveryFieldMappedBothWays;

TEST(SettingsCfg, RateFieldsMappedBothWays) {
  expectEveryFieldMappedBothWays<RateConfig>(rateSettingsCodec(), {"reset_adaptive"});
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
