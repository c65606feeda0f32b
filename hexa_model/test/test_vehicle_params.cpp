#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "hexa_model/vehicle_params_io.h"

using hexa_model::loadVehicleParams;
using hexa_model::parseVehicleParams;
using hexa_model::Spin;

namespace {
std::string configPath(const std::string& airframe) {
  return std::string(HEXA_CONFIG_DIR) + "/" + airframe + ".yaml";
}
std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
// Removes the first line containing `key` (a crude but sufficient way to drop a key).
std::string withoutLine(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  if (at == std::string::npos) return text;
  const auto begin = text.rfind('\n', at);
  const auto end = text.find('\n', at);
  return text.substr(0, begin) + text.substr(end);
}
}  // namespace

TEST(VehicleParams, PaperHexacopterMatchesTable1) {
  const auto p = loadVehicleParams(configPath("hexa_x_paper"));
  EXPECT_EQ(p.name, "hexa_x_paper");
  EXPECT_DOUBLE_EQ(p.mass, 6.08);
  EXPECT_DOUBLE_EQ(p.inertia(0, 0), 0.2972);
  EXPECT_DOUBLE_EQ(p.inertia(1, 1), 0.2921);
  EXPECT_DOUBLE_EQ(p.inertia(2, 2), 0.5823);
  EXPECT_DOUBLE_EQ(p.rotor_inertia, 7.84e-5);
  EXPECT_DOUBLE_EQ(p.thrust_coefficient, 6.9e-7);
  EXPECT_DOUBLE_EQ(p.torque_coefficient, 1.38e-8);
  ASSERT_EQ(p.numRotors(), 6);
  // DESIGN.md numbering: 1 right, 2 left, 3 front-left, 4 rear-right, 5 front-right, 6 rear-left.
  EXPECT_NEAR(p.rotors[0].position().y(), -0.5, 1e-12);
  EXPECT_NEAR(p.rotors[1].position().y(), 0.5, 1e-12);
  EXPECT_GT(p.rotors[2].position().x(), 0.0);
  EXPECT_GT(p.rotors[2].position().y(), 0.0);
  EXPECT_LT(p.rotors[3].position().x(), 0.0);
  EXPECT_LT(p.rotors[3].position().y(), 0.0);
  EXPECT_GT(p.rotors[4].position().x(), 0.0);
  EXPECT_LT(p.rotors[4].position().y(), 0.0);
  EXPECT_LT(p.rotors[5].position().x(), 0.0);
  EXPECT_GT(p.rotors[5].position().y(), 0.0);
  // 1, 3, 6 clockwise seen from above; 2, 4, 5 counter-clockwise.
  const Spin expected[6] = {Spin::kClockwise,        Spin::kCounterClockwise, Spin::kClockwise,
                            Spin::kCounterClockwise, Spin::kCounterClockwise, Spin::kClockwise};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(p.rotors[i].spin, expected[i]) << "rotor " << i + 1;
}

TEST(VehicleParams, AllAirframesLoadAndValidate) {
  for (const char* name : {"hexa_x_paper", "hexa_plus_lecture", "quad_x"}) {
    EXPECT_NO_THROW(loadVehicleParams(configPath(name))) << name;
  }
  EXPECT_EQ(loadVehicleParams(configPath("quad_x")).numRotors(), 4);
}

TEST(VehicleParams, MissingPhysicalParameterIsALoudError) {
  const std::string text = readFile(configPath("hexa_x_paper"));
  for (const char* key : {"mass:", "rotor_inertia:", "thrust_coefficient:", "time_constant:", "zz:",
                          "speed_max:", "linear_drag:"}) {
    try {
      parseVehicleParams(withoutLine(text, key), "test");
      ADD_FAILURE() << "no error without " << key;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      const std::string bare = std::string(key).substr(0, std::string(key).size() - 1);
      EXPECT_NE(what.find(bare), std::string::npos) << "message does not name the key: " << what;
    }
  }
}

TEST(VehicleParams, UnphysicalValuesAreRefused) {
  const std::string text = readFile(configPath("hexa_x_paper"));
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_THROW(parseVehicleParams(replaced("mass: 6.08", "mass: -1"), "t"), std::runtime_error);
  EXPECT_THROW(parseVehicleParams(replaced("xx: 0.2972", "xx: 0.0"), "t"), std::runtime_error);
  EXPECT_THROW(parseVehicleParams(replaced("spin: cw}    # 1", "spin: up}    # 1"), "t"),
               std::runtime_error);
  // 6.08 kg cannot hover when the rotors top out at 1000 rad/s.
  EXPECT_THROW(parseVehicleParams(replaced("speed_max: 6000.0", "speed_max: 1000.0"), "t"),
               std::runtime_error);
  EXPECT_THROW(parseVehicleParams("mass: [1, 2", "t"), std::runtime_error);
  EXPECT_THROW(loadVehicleParams("/nonexistent/hexa.yaml"), std::runtime_error);
}
