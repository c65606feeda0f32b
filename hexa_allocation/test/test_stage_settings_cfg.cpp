// Every field of cfg/Allocation.cfg and cfg/MotorController.cfg is mapped to the stage's settings
// both ways by its table (hexa_allocation/stage_settings.h), and the cfg defaults are the
// library's defaults, and each cfg enum offers exactly the table's choices. No ROS master needed.
#include <gtest/gtest.h>

#include "hexa_allocation/AllocationConfig.h"
#include "hexa_allocation/MotorControllerConfig.h"
#include "hexa_allocation/stage_settings.h"
#include "hexa_model/testing/cfg_round_trip.h"

using namespace hexa_allocation;
using hexa_model::settingsFromConfig;
using hexa_model::testing::expectEveryFieldMappedBothWays;

TEST(StageSettingsCfg, AllocationFieldsMappedBothWays) {
  // Includes: the cfg's strategy enum lists exactly the registry's names (the table's choices
  // are allocatorStrategies()).
  expectEveryFieldMappedBothWays<AllocationConfig>(allocationSettingsCodec());
}

TEST(StageSettingsCfg, MotorControllerFieldsMappedBothWays) {
  expectEveryFieldMappedBothWays<MotorControllerConfig>(motorControllerSettingsCodec());
}

TEST(StageSettingsCfg, RefusalsNameTheField) {
  AllocationConfig config = AllocationConfig::__getDefault__();
  config.strategy = "no_such_strategy";
  try {
    settingsFromConfig(config, allocationSettingsCodec());
    FAIL() << "an unknown strategy was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("strategy must be one of prioritized"), std::string::npos)
        << e.what();
  }
  MotorControllerConfig motor = MotorControllerConfig::__getDefault__();
  motor.mode = "closed";
  EXPECT_THROW(settingsFromConfig(motor, motorControllerSettingsCodec()), std::invalid_argument);
}
