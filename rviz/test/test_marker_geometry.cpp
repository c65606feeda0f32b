#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "hexa_model/vehicle_params_io.h"
#include "hexa_rviz/marker_geometry.h"

using hexa_rviz::Rgba;
using hexa_rviz::RotorCondition;
using hexa_rviz::RotorHealth;
using hexa_rviz::Trail;
using hexa_rviz::VehicleGeometry;
namespace colours = hexa_rviz::colours;

namespace {

hexa_model::VehicleParams airframe(const std::string& name) {
  return hexa_model::loadVehicleParams(std::string(HEXA_CONFIG_DIR) + "/" + name + ".yaml");
}

void expectColour(const Rgba& expected, const Rgba& actual, const std::string& what) {
  EXPECT_NEAR(expected.r, actual.r, 1e-12) << what;
  EXPECT_NEAR(expected.g, actual.g, 1e-12) << what;
  EXPECT_NEAR(expected.b, actual.b, 1e-12) << what;
  EXPECT_NEAR(expected.a, actual.a, 1e-12) << what;
}

bool sameColour(const Rgba& a, const Rgba& b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b) < 1e-9;
}

constexpr double kDeg = M_PI / 180.0;

}  // namespace

TEST(RotorColour, SpeedScaleBlueGreenYellow) {
  const double lo = 200.0, hi = 6000.0;
  expectColour(colours::kSpeedLow, hexa_rviz::rotorColour(lo, RotorCondition::kNormal, lo, hi),
               "speed_min");
  expectColour(colours::kSpeedMid,
               hexa_rviz::rotorColour(0.5 * (lo + hi), RotorCondition::kNormal, lo, hi), "middle");
  expectColour(colours::kSpeedHigh, hexa_rviz::rotorColour(hi, RotorCondition::kNormal, lo, hi),
               "speed_max");
  // Out of range speeds are clamped, NaN shows as the lowest speed.
  expectColour(colours::kSpeedHigh,
               hexa_rviz::rotorColour(2.0 * hi, RotorCondition::kNormal, lo, hi), "above max");
  expectColour(colours::kSpeedLow, hexa_rviz::rotorColour(0.0, RotorCondition::kNormal, lo, hi),
               "below min");
  expectColour(colours::kSpeedLow, hexa_rviz::rotorColour(NAN, RotorCondition::kNormal, lo, hi),
               "NaN");
  // A quarter of the way: half-way between blue and green.
  const Rgba q = hexa_rviz::rotorColour(lo + 0.25 * (hi - lo), RotorCondition::kNormal, lo, hi);
  EXPECT_NEAR(q.g, 0.5 * (colours::kSpeedLow.g + colours::kSpeedMid.g), 1e-12);
  EXPECT_NEAR(q.b, 0.5 * (colours::kSpeedLow.b + colours::kSpeedMid.b), 1e-12);
  // Monotone: green rises on the first half, red rises on the second.
  double last_g = -1.0, last_r = -1.0;
  for (int k = 0; k <= 10; ++k) {
    const Rgba c =
        hexa_rviz::rotorColour(lo + 0.05 * k * (hi - lo), RotorCondition::kNormal, lo, hi);
    EXPECT_GE(c.g, last_g);
    last_g = c.g;
    const Rgba d =
        hexa_rviz::rotorColour(lo + (0.5 + 0.05 * k) * (hi - lo), RotorCondition::kNormal, lo, hi);
    EXPECT_GE(d.r, last_r);
    last_r = d.r;
  }
}

TEST(RotorColour, SaturatedAndFailedAreDistinctFromEverySpeed) {
  const double lo = 200.0, hi = 6000.0;
  for (double w : {0.0, lo, 3000.0, hi, 1e5}) {
    expectColour(colours::kSaturated, hexa_rviz::rotorColour(w, RotorCondition::kSaturated, lo, hi),
                 "saturated");
    expectColour(colours::kFailed, hexa_rviz::rotorColour(w, RotorCondition::kFailed, lo, hi),
                 "failed");
  }
  EXPECT_FALSE(sameColour(colours::kSaturated, colours::kFailed));
  for (int k = 0; k <= 100; ++k) {
    const Rgba c =
        hexa_rviz::rotorColour(lo + 0.01 * k * (hi - lo), RotorCondition::kNormal, lo, hi);
    // No speed looks like a saturated (red: no green, no blue) or failed (dark) rotor.
    EXPECT_GT(c.g + c.b, 0.5) << k;
    EXPECT_GT(c.r + c.g + c.b, 0.5) << k;
  }
}

TEST(VehicleGeometry, PaperHexacopterArmsFollowPaperNumbering) {
  const auto p = airframe("hexa_x_paper");
  const VehicleGeometry g(p, 0.1);
  ASSERT_EQ(g.numRotors(), 6);
  const double L = 0.5, c30 = L * std::cos(30.0 * kDeg), s30 = L * std::sin(30.0 * kDeg);
  // Paper / PX4 Hexa-X: 1 right, 2 left, 3 front-left, 4 rear-right, 5 front-right, 6 rear-left.
  const Eigen::Vector3d expected[6] = {{0.0, -L, 0.0},    {0.0, L, 0.0},    {c30, s30, 0.0},
                                       {-c30, -s30, 0.0}, {c30, -s30, 0.0}, {-c30, s30, 0.0}};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR((g.hubsBody()[i] - expected[i]).norm(), 0.0, 1e-12) << "rotor " << i + 1;
  }
  EXPECT_DOUBLE_EQ(g.meanArm(), 0.5);
}

TEST(VehicleGeometry, DiscsNeverOverlapOnAnyAirframe) {
  for (const char* name : {"hexa_x_paper", "hexa_plus_lecture", "quad_x"}) {
    const auto p = airframe(name);
    const VehicleGeometry g(p, VehicleGeometry::defaultThrustArrowScale(p));
    EXPECT_EQ(g.numRotors(), p.numRotors()) << name;
    EXPECT_GT(g.rotorRadius(), 0.2 * g.meanArm()) << name;
    for (int i = 0; i < g.numRotors(); ++i) {
      for (int j = i + 1; j < g.numRotors(); ++j) {
        EXPECT_LT(2.0 * g.rotorRadius(), (g.hubsBody()[i] - g.hubsBody()[j]).norm())
            << name << " rotors " << i + 1 << ", " << j + 1;
      }
    }
  }
}

TEST(VehicleGeometry, PoseMovesAndTurnsTheVehicle) {
  const VehicleGeometry g(airframe("hexa_x_paper"), 0.1);
  const Eigen::Vector3d pos(1.0, 2.0, 3.0);
  const Eigen::VectorXd omega = Eigen::VectorXd::Constant(6, 3795.0);
  // Yaw +90 deg: the nose points to world +y, so the right side (rotor 1) is world +x.
  const auto v = g.compute(pos, hexa_rviz::quaternionFromEuler(0.0, 0.0, M_PI / 2), omega, {});
  ASSERT_EQ(v.rotors.size(), 6u);
  EXPECT_NEAR((v.rotors[0].hub - (pos + Eigen::Vector3d(0.5, 0.0, 0.0))).norm(), 0.0, 1e-12);
  EXPECT_NEAR((v.rotors[1].hub - (pos + Eigen::Vector3d(-0.5, 0.0, 0.0))).norm(), 0.0, 1e-12);
  // Arm centres half-way to the hub, arm x axis pointing at the hub.
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR((v.arm_centres[i] - 0.5 * (pos + v.rotors[i].hub)).norm(), 0.0, 1e-12);
    const Eigen::Vector3d along = v.arm_orientations[i] * Eigen::Vector3d::UnitX();
    EXPECT_NEAR((pos + 0.5 * along - v.rotors[i].hub).norm(), 0.0, 1e-12) << i + 1;
  }
  // Positive roll (REP-103, FLU): the right side goes down.
  const auto rolled = g.compute(pos, hexa_rviz::quaternionFromEuler(0.2, 0.0, 0.0), omega, {});
  EXPECT_NEAR(rolled.rotors[0].hub.z() - pos.z(), -0.5 * std::sin(0.2), 1e-12);
  EXPECT_NEAR(rolled.rotors[1].hub.z() - pos.z(), 0.5 * std::sin(0.2), 1e-12);
}

TEST(VehicleGeometry, ThrustArrowsProportionalToCtOmegaSquaredAlongBodyZ) {
  const auto p = airframe("hexa_x_paper");
  const double scale = 0.05;  // m/N
  const VehicleGeometry g(p, scale);
  Eigen::VectorXd omega(6);
  omega << 1000.0, 2000.0, 3000.0, 4000.0, 5000.0, 6000.0;
  const Eigen::Quaterniond q = hexa_rviz::quaternionFromEuler(0.3, -0.2, 1.0);
  const auto v = g.compute(Eigen::Vector3d(0, 0, 2), q, omega, {});
  const Eigen::Vector3d body_z = q * Eigen::Vector3d::UnitZ();
  for (int i = 0; i < 6; ++i) {
    const double thrust = p.thrust_coefficient * omega[i] * omega[i];
    EXPECT_NEAR(v.rotors[i].thrust, thrust, 1e-12);
    const Eigen::Vector3d arrow = v.rotors[i].thrust_tip - v.rotors[i].hub;
    EXPECT_NEAR(arrow.norm(), scale * thrust, 1e-12);
    EXPECT_NEAR(arrow.normalized().dot(body_z), 1.0, 1e-12);
  }
  // Twice the speed, four times the arrow.
  EXPECT_NEAR((v.rotors[3].thrust_tip - v.rotors[3].hub).norm(),
              4.0 * (v.rotors[1].thrust_tip - v.rotors[1].hub).norm(), 1e-12);
}

TEST(VehicleGeometry, DefaultArrowScaleDrawsHoverThrustAsLongAsAnArm) {
  const auto p = airframe("hexa_x_paper");
  const VehicleGeometry g(p, VehicleGeometry::defaultThrustArrowScale(p));
  const double hover_omega = std::sqrt(p.mass * p.gravity / (6.0 * p.thrust_coefficient));
  const auto v = g.compute(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(),
                           Eigen::VectorXd::Constant(6, hover_omega), {});
  for (const auto& r : v.rotors) EXPECT_NEAR((r.thrust_tip - r.hub).norm(), 0.5, 1e-9);
}

TEST(VehicleGeometry, HealthSelectsFailedAndSaturatedRotors) {
  const auto p = airframe("hexa_x_paper");
  const VehicleGeometry g(p, 0.05);
  Eigen::VectorXd omega = Eigen::VectorXd::Constant(6, 4000.0);
  omega[1] = p.motor.speed_max;
  RotorHealth health;
  health.saturated = {true, true, false, false, false, false};  // rotor 1: failed wins
  health.efficiency = {0.0, 1.0, 1.0, 0.5, 1.0, 1.0};
  const auto v = g.compute(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), omega, health);
  EXPECT_EQ(v.rotors[0].condition, RotorCondition::kFailed);
  EXPECT_EQ(v.rotors[1].condition, RotorCondition::kSaturated);
  EXPECT_EQ(v.rotors[2].condition, RotorCondition::kNormal);
  expectColour(colours::kFailed, v.rotors[0].colour, "rotor 1");
  expectColour(colours::kSaturated, v.rotors[1].colour, "rotor 2");
  expectColour(
      hexa_rviz::rotorColour(4000.0, RotorCondition::kNormal, p.motor.speed_min, p.motor.speed_max),
      v.rotors[2].colour, "rotor 3");
  // A failed rotor delivers no thrust; a weakened one its share of c_T omega^2.
  EXPECT_EQ(v.rotors[0].thrust, 0.0);
  EXPECT_NEAR((v.rotors[0].thrust_tip - v.rotors[0].hub).norm(), 0.0, 1e-15);
  EXPECT_NEAR(v.rotors[3].thrust, 0.5 * p.thrust_coefficient * 4000.0 * 4000.0, 1e-12);
}

TEST(VehicleGeometry, RefusesInconsistentInput) {
  const auto p = airframe("hexa_x_paper");
  EXPECT_THROW(VehicleGeometry(p, 0.0), std::invalid_argument);
  EXPECT_THROW(VehicleGeometry(p, NAN), std::invalid_argument);
  auto broken = p;
  broken.mass = hexa_model::kUnset;
  EXPECT_THROW(VehicleGeometry(broken, 0.1), std::invalid_argument);
  const VehicleGeometry g(p, 0.1);
  const Eigen::Quaterniond I = Eigen::Quaterniond::Identity();
  EXPECT_THROW(g.compute(Eigen::Vector3d::Zero(), I, Eigen::VectorXd::Zero(4), {}),
               std::invalid_argument);
  RotorHealth short_health;
  short_health.efficiency = {1.0, 1.0};
  EXPECT_THROW(g.compute(Eigen::Vector3d::Zero(), I, Eigen::VectorXd::Zero(6), short_health),
               std::invalid_argument);
}

TEST(VehicleGeometry, GhostLinesAreTheArmsAndTheNoseOfTheCommandedAttitude) {
  const VehicleGeometry g(airframe("hexa_x_paper"), 0.1);
  const Eigen::Vector3d pos(0.0, 0.0, 2.0);
  const auto lines = g.ghostLines(pos, hexa_rviz::quaternionFromEuler(0.0, 0.0, M_PI));
  ASSERT_EQ(lines.size(), 14u);
  for (std::size_t k = 0; k < lines.size(); k += 2) EXPECT_EQ(lines[k], pos);
  // Yaw 180 deg: rotor 1 (right) is at world +y, the nose at world -x.
  EXPECT_NEAR((lines[1] - (pos + Eigen::Vector3d(0.0, 0.5, 0.0))).norm(), 0.0, 1e-12);
  EXPECT_NEAR((lines[13] - (pos + Eigen::Vector3d(-0.5, 0.0, 0.0))).norm(), 0.0, 1e-12);
}

TEST(QuaternionFromEuler, ZyxOrder) {
  const double roll = 0.1, pitch = -0.4, yaw = 2.0;
  const Eigen::Matrix3d R = hexa_rviz::quaternionFromEuler(roll, pitch, yaw).toRotationMatrix();
  // Third row of R_z R_y R_x: (-sin(theta), sin(phi) cos(theta), cos(phi) cos(theta)).
  EXPECT_NEAR(R(2, 0), -std::sin(pitch), 1e-12);
  EXPECT_NEAR(R(2, 1), std::sin(roll) * std::cos(pitch), 1e-12);
  EXPECT_NEAR(R(2, 2), std::cos(roll) * std::cos(pitch), 1e-12);
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), yaw, 1e-12);
}

TEST(Trail, BoundedRingBufferOldestFirst) {
  Trail t(5, 0.1);
  EXPECT_EQ(t.capacity(), 5u);
  for (int k = 0; k < 12; ++k) EXPECT_TRUE(t.offer(0.125 * k, Eigen::Vector3d(k, 0, 0)));
  ASSERT_EQ(t.size(), 5u);
  const auto pts = t.points();
  for (int k = 0; k < 5; ++k) EXPECT_EQ(pts[k].x(), 7.0 + k);
}

TEST(Trail, SamplesOncePerPeriodAndRestartsWhenTimeGoesBack) {
  Trail t(100, 0.125);
  int stored = 0;
  // Binary fractions keep the comparison exact: samples at t = 0, 0.125, ..., 1 s.
  for (int k = 0; k <= 1024; ++k) stored += t.offer(k / 1024.0, Eigen::Vector3d(k, 0, 0)) ? 1 : 0;
  EXPECT_EQ(stored, 9);
  EXPECT_EQ(t.points()[1].x(), 128.0);
  EXPECT_FALSE(t.offer(2.0, Eigen::Vector3d(NAN, 0, 0)));
  EXPECT_EQ(t.size(), 9u);
  EXPECT_TRUE(t.offer(0.5, Eigen::Vector3d(1, 2, 3)));  // sim restarted
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t.points()[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(Trail(1, 0.1), std::invalid_argument);
  EXPECT_THROW(Trail(10, -1.0), std::invalid_argument);
}
