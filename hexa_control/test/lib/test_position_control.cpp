// Position controllers of lecture 11 section 2 in ENU: analytic outputs, saturation modes,
// comparison with the lecture's NED formulas, anti-windup, bad input.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "hexa_control/position_control.h"

using namespace hexa_control;

namespace {

constexpr double kMass = 6.08;
constexpr double kG = 9.81;

PositionPlantConstants plant() { return PositionPlantConstants{kMass, kG}; }

PositionLimits limits(SaturationMode mode = SaturationMode::kDirectionPreserving) {
  PositionLimits l;
  l.mode = mode;
  l.tilt = 0.35;
  l.thrust_min = 5.0;
  l.thrust_max = 140.0;
  return l;
}

CascadeGains cascadeGains() {
  CascadeGains g;
  g.position_p = Eigen::Vector3d(1.0, 1.0, 1.5);
  g.velocity_p = Eigen::Vector3d(2.0, 2.0, 3.0);
  g.velocity_i = Eigen::Vector3d(0.5, 0.5, 1.0);
  g.velocity_d = Eigen::Vector3d::Zero();
  g.integral_limit = 1e300;     // unbounded integral and
  g.tilt_compensation = false;  // the lecture's thrust form: the analytic checks below use both
  return g;
}

}  // namespace

TEST(PositionControl, APsiEnuSignsAndInverse) {
  // ENU: v_h' = g A_psi (phi, theta). psi = 0: theta > 0 (nose down, FLU) accelerates +x,
  // phi > 0 (right wing down) accelerates -y.
  const Eigen::Vector2d acc = kG * matrixAPsi(0.0) * Eigen::Vector2d(0.0, 0.1);
  EXPECT_NEAR(acc.x(), kG * 0.1, 1e-12);
  EXPECT_NEAR(acc.y(), 0.0, 1e-12);
  const Eigen::Vector2d acc2 = kG * matrixAPsi(0.0) * Eigen::Vector2d(0.1, 0.0);
  EXPECT_NEAR(acc2.y(), -kG * 0.1, 1e-12);
  for (double yaw : {-2.0, 0.3, 1.9}) {
    EXPECT_LT((matrixAPsi(yaw) * matrixAPsiInverse(yaw) - Eigen::Matrix2d::Identity()).norm(),
              1e-15);
  }
  // Linearised exact model: R e3 horizontal part ~ A_psi (phi, theta) for small angles.
  const double phi = 0.01, theta = -0.02, psi = 0.7;
  const Eigen::Vector3d r3 = rotationFromEulerZYX(Eigen::Vector3d(phi, theta, psi)).col(2);
  EXPECT_LT((r3.head<2>() - matrixAPsi(psi) * Eigen::Vector2d(phi, theta)).norm(), 1e-3 * 0.02);
}

TEST(PositionControl, TraditionalPidMatchesLectureNed) {
  // ENU controller vs the lecture's NED formula Theta_hd = -g^-1 A_psi^-1 (a_hd - K_d e_v - K_p
  // e_p) and f_d = m g - m (a_zd - k_d e_vz - k_p e_pz), compared through the frame conversion.
  TraditionalPidGains gains;
  gains.kp = Eigen::Vector3d(0.8, 0.8, 1.2);  // equal x/y gains: frame swap x<->y is harmless
  gains.kd = Eigen::Vector3d(1.6, 1.6, 2.0);
  gains.tilt_compensation = false;  // the lecture's formula
  PositionLimits lim = limits();
  lim.tilt = 1.4;  // no saturation in this test
  const TraditionalPositionPid ctrl(plant(), gains, lim);
  PositionReference ref;
  ref.position = Eigen::Vector3d(1.0, -0.5, 2.0);
  ref.velocity = Eigen::Vector3d(0.2, 0.1, 0.0);
  ref.acceleration = Eigen::Vector3d(0.1, -0.2, 0.3);
  ref.yaw = 0.4;
  PositionMeasurement meas;
  meas.position = Eigen::Vector3d(0.7, -0.2, 1.8);
  meas.velocity = Eigen::Vector3d(0.0, 0.3, -0.1);
  meas.yaw = 0.5;
  const EulerAttitudeCommand c = ctrl.update(ref, meas, 0.001);
  ASSERT_TRUE(c.valid);

  const Eigen::Matrix3d t = nedFromEnu();
  const Eigen::Vector3d p = t * meas.position, v = t * meas.velocity;
  const Eigen::Vector3d pd = t * ref.position, vd = t * ref.velocity, ad = t * ref.acceleration;
  const double psi_n = M_PI / 2 - meas.yaw;
  const Eigen::Vector2d a_h = ad.head<2>() - gains.kd.head<2>().cwiseProduct((v - vd).head<2>()) -
                              gains.kp.head<2>().cwiseProduct((p - pd).head<2>());
  const Eigen::Vector2d theta_ned = -matrixAPsiInverse(psi_n) * a_h / kG;
  const double f_ned = kMass * kG - kMass * (ad.z() - gains.kd.z() * (v.z() - vd.z()) -
                                             gains.kp.z() * (p.z() - pd.z()));
  EXPECT_NEAR(c.roll, theta_ned.x(), 1e-12);    // roll_ned = roll_enu
  EXPECT_NEAR(c.pitch, -theta_ned.y(), 1e-12);  // pitch_ned = -pitch_enu
  EXPECT_NEAR(c.thrust, f_ned, 1e-9);
  EXPECT_NEAR(c.yaw, ref.yaw, 1e-15);
  EXPECT_FALSE(c.tilt_saturated);
}

TEST(PositionControl, CascadeAnalyticFirstStep) {
  CascadePositionController ctrl(plant(), cascadeGains(), limits());
  PositionReference ref;
  ref.position = Eigen::Vector3d(0.2, 0.0, 1.0);
  PositionMeasurement meas;
  meas.position = Eigen::Vector3d(0.0, 0.0, 1.0);
  const double dt = 0.01;
  const EulerAttitudeCommand c = ctrl.update(ref, meas, dt);
  // v_d = (0.2, 0, 0), e_v = (-0.2, 0, 0), int = e_v dt, a_x = -2 (-0.2) - 0.5 (-0.002) = 0.401.
  EXPECT_NEAR(c.acceleration_d.x(), 0.401, 1e-12);
  EXPECT_NEAR(c.pitch, 0.401 / kG, 1e-12);  // nose down to go +x
  EXPECT_NEAR(c.roll, 0.0, 1e-15);
  EXPECT_NEAR(c.thrust, kMass * kG, 1e-9);
}

TEST(PositionControl, TiltSaturationModes) {
  // Large error towards (8, 2): sat_gd keeps the direction of (roll, pitch), sat does not.
  PositionReference ref;
  ref.position = Eigen::Vector3d(8.0, 2.0, 0.0);
  PositionMeasurement meas;
  for (SaturationMode mode : {SaturationMode::kPerAxis, SaturationMode::kDirectionPreserving}) {
    CascadePositionController ctrl(plant(), cascadeGains(), limits(mode));
    const EulerAttitudeCommand c = ctrl.update(ref, meas, 0.001);
    EXPECT_TRUE(c.tilt_saturated);
    EXPECT_LE(std::max(std::abs(c.roll), std::abs(c.pitch)), 0.35 + 1e-12);
    // Acceleration direction actually commanded (small-angle model): g A_psi Theta.
    const Eigen::Vector2d acc = kG * matrixAPsi(0.0) * Eigen::Vector2d(c.roll, c.pitch);
    const double dir = std::atan2(acc.y(), acc.x());
    if (mode == SaturationMode::kDirectionPreserving) {
      EXPECT_NEAR(dir, std::atan2(2.0, 8.0), 1e-9);
    } else {
      EXPECT_NEAR(dir, M_PI / 4, 1e-9);  // both axes clipped at 0.35
    }
  }
}

TEST(PositionControl, VelocityErrorSaturationModes) {
  // a_1 on e_v: with a = 0.5 m/s and v_d = (4, 1): sat_gd -> (-0.5, -0.125), sat -> (-0.5, -0.5).
  CascadeGains g = cascadeGains();
  g.velocity_i.setZero();
  for (SaturationMode mode : {SaturationMode::kPerAxis, SaturationMode::kDirectionPreserving}) {
    PositionLimits l = limits(mode);
    l.horizontal_velocity_error = 0.5;
    l.tilt = 1.0;
    CascadePositionController ctrl(plant(), g, l);
    PositionReference ref;
    ref.position = Eigen::Vector3d(4.0, 1.0, 0.0);
    const EulerAttitudeCommand c = ctrl.update(ref, PositionMeasurement(), 0.001);
    EXPECT_TRUE(c.velocity_error_saturated);
    const double expect_y = mode == SaturationMode::kPerAxis ? 1.0 : 0.25;  // 2 * 0.5 or 2 * 0.125
    EXPECT_NEAR(c.acceleration_d.x(), 1.0, 1e-12);
    EXPECT_NEAR(c.acceleration_d.y(), expect_y, 1e-12);
  }
}

TEST(PositionControl, ThrustSaturationAndTiltCompensation) {
  CascadeGains g = cascadeGains();
  PositionLimits l = limits();
  CascadePositionController ctrl(plant(), g, l);
  PositionReference ref;
  ref.position = Eigen::Vector3d(0.0, 0.0, 100.0);  // far above: thrust hits f_max
  const EulerAttitudeCommand up = ctrl.update(ref, PositionMeasurement(), 0.001);
  EXPECT_DOUBLE_EQ(up.thrust, l.thrust_max);
  EXPECT_TRUE(up.thrust_saturated);
  ref.position.z() = -100.0;
  ctrl.reset();
  const EulerAttitudeCommand down = ctrl.update(ref, PositionMeasurement(), 0.001);
  EXPECT_DOUBLE_EQ(down.thrust, l.thrust_min);

  // Tilt compensation divides by cos(phi) cos(theta).
  g.tilt_compensation = true;
  g.velocity_i.setZero();
  CascadePositionController comp(plant(), g, l);
  ref.position = Eigen::Vector3d(0.1, 0.0, 0.0);
  const EulerAttitudeCommand c = comp.update(ref, PositionMeasurement(), 0.001);
  EXPECT_NEAR(c.thrust, kMass * kG / (std::cos(c.roll) * std::cos(c.pitch)), 1e-9);
  EXPECT_GT(c.thrust, kMass * kG);
}

TEST(PositionControl, IntegralFrozenWhileTiltSaturated) {
  CascadePositionController ctrl(plant(), cascadeGains(), limits());
  PositionReference ref;
  ref.position = Eigen::Vector3d(50.0, 0.0, 0.0);
  EulerAttitudeCommand c;
  for (int i = 0; i < 1000; ++i) c = ctrl.update(ref, PositionMeasurement(), 0.001);
  EXPECT_TRUE(c.tilt_saturated);
  // Only the first step (before the saturation was known) integrated: |int| = 50 * 0.001.
  CascadePositionController fresh(plant(), cascadeGains(), limits());
  const EulerAttitudeCommand first = fresh.update(ref, PositionMeasurement(), 0.001);
  EXPECT_NEAR(c.acceleration_d.x(), first.acceleration_d.x(), 1e-12);
}

TEST(PositionControl, BadInputGivesSafeCommandAndKeepsState) {
  CascadePositionController ctrl(plant(), cascadeGains(), limits());
  PositionReference ref;
  ref.position = Eigen::Vector3d(0.3, 0.0, 0.0);
  ref.yaw = 0.5;
  ctrl.update(ref, PositionMeasurement(), 0.001);
  PositionReference bad = ref;
  bad.position.x() = std::numeric_limits<double>::quiet_NaN();
  const EulerAttitudeCommand s = ctrl.update(bad, PositionMeasurement(), 0.001);
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.roll, 0.0);
  EXPECT_EQ(s.pitch, 0.0);
  EXPECT_DOUBLE_EQ(s.yaw, 0.5);
  EXPECT_NEAR(s.thrust, kMass * kG, 1e-9);
  PositionMeasurement bad_meas;
  bad_meas.velocity.y() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ctrl.update(ref, bad_meas, 0.001).valid);
  // State untouched: the next good step equals that of a controller that never saw bad input.
  CascadePositionController twin(plant(), cascadeGains(), limits());
  twin.update(ref, PositionMeasurement(), 0.001);
  EXPECT_NEAR(ctrl.update(ref, PositionMeasurement(), 0.001).pitch,
              twin.update(ref, PositionMeasurement(), 0.001).pitch, 1e-15);
  // An unusable dt computes an output but does not integrate.
  const EulerAttitudeCommand a = twin.update(ref, PositionMeasurement(), -1.0);
  const EulerAttitudeCommand b = twin.update(ref, PositionMeasurement(), std::nan(""));
  EXPECT_TRUE(a.valid);
  EXPECT_DOUBLE_EQ(a.pitch, b.pitch);
  // Rotation-matrix controller: safe level R_d at the reference yaw.
  RotationMatrixPositionController rm(plant(), cascadeGains(), limits());
  const RotationCommand rc = rm.update(bad, PositionMeasurement(), 0.001);
  EXPECT_FALSE(rc.valid);
  EXPECT_LT((rc.rotation - rotationFromEulerZYX(Eigen::Vector3d(0, 0, 0.5))).norm(), 1e-15);
}

TEST(PositionControl, ValidationThrows) {
  EXPECT_THROW(CascadePositionController(PositionPlantConstants{0.0, kG}, cascadeGains(), limits()),
               std::invalid_argument);
  PositionLimits l = limits();
  l.thrust_max = l.thrust_min;
  EXPECT_THROW(CascadePositionController(plant(), cascadeGains(), l), std::invalid_argument);
  l = limits();
  l.tilt = M_PI / 2;
  EXPECT_THROW(CascadePositionController(plant(), cascadeGains(), l), std::invalid_argument);
  CascadeGains g = cascadeGains();
  g.velocity_p.x() = -1.0;
  EXPECT_THROW(CascadePositionController(plant(), g, limits()), std::invalid_argument);
  CascadePositionController ok(plant(), cascadeGains(), limits());
  g.velocity_p.x() = std::nan("");
  EXPECT_THROW(ok.setGains(g), std::invalid_argument);
  EXPECT_DOUBLE_EQ(ok.gains().velocity_p.x(), 2.0);  // previous gains kept
}

TEST(PositionControl, RotationMatrixFromAccelerationMatchesLectureNed) {
  // f_d = m r3^T (g e3 - a_d) and R_d (large-angle branch 0) of the lecture in NED, converted.
  PositionLimits l = limits();
  l.tilt = 1.5;
  l.thrust_max = 1000.0;
  const Eigen::Vector3d a_enu(2.5, -1.5, 1.0);
  const double yaw_enu = -0.8;
  const RotationCommand c = RotationMatrixPositionController::fromAcceleration(
      a_enu, yaw_enu, plant(), l, RotationConstruction::kLargeAngleEuler, BranchSelection::kHeading,
      Eigen::Matrix3d::Identity());
  const Eigen::Vector3d a_ned = nedFromEnu() * a_enu;
  const Eigen::Vector3d r3n = (kG * Eigen::Vector3d::UnitZ() - a_ned).normalized();
  const double f_ned = kMass * r3n.dot(kG * Eigen::Vector3d::UnitZ() - a_ned);
  EXPECT_NEAR(c.thrust, f_ned, 1e-9);
  EXPECT_LT((rotationNedFromEnu(c.rotation).col(2) - r3n).norm(), 1e-12);
  EXPECT_EQ(c.branch, 0);
  // The commanded specific force reproduces a_d: (f/m) R e3 - g e3 = a_d.
  EXPECT_LT(((c.thrust / kMass) * c.rotation.col(2) - kG * Eigen::Vector3d::UnitZ() - a_enu).norm(),
            1e-9);
  EXPECT_NEAR(c.yaw, yaw_enu, 1e-12);
  // Small-angle construction: same thrust axis and thrust.
  const RotationCommand s = RotationMatrixPositionController::fromAcceleration(
      a_enu, yaw_enu, plant(), l, RotationConstruction::kSmallAngle, BranchSelection::kHeading,
      Eigen::Matrix3d::Identity());
  EXPECT_LT((s.rotation.col(2) - c.rotation.col(2)).norm(), 1e-12);
  EXPECT_NEAR(s.thrust, c.thrust, 1e-9);
}

TEST(PositionControl, RotationMatrixSaturations) {
  PositionLimits l = limits(SaturationMode::kDirectionPreserving);
  l.horizontal_acceleration = 3.0;
  l.tilt = 0.5;
  const Eigen::Vector3d a(12.0, 4.0, 0.0);
  const RotationCommand gd = RotationMatrixPositionController::fromAcceleration(
      a, 0.0, plant(), l, RotationConstruction::kLargeAngleEuler, BranchSelection::kHeading,
      Eigen::Matrix3d::Identity());
  EXPECT_TRUE(gd.acceleration_saturated);
  EXPECT_FALSE(gd.tilt_saturated);
  EXPECT_NEAR(gd.acceleration_d.x(), 3.0, 1e-12);
  EXPECT_NEAR(gd.acceleration_d.y(), 1.0, 1e-12);
  // atan(sqrt(10)/9.81) = 0.312 > 0.3: the tilt bound scales a_h, direction and a_z kept.
  l.tilt = 0.3;
  const RotationCommand cone = RotationMatrixPositionController::fromAcceleration(
      a, 0.0, plant(), l, RotationConstruction::kLargeAngleEuler, BranchSelection::kHeading,
      Eigen::Matrix3d::Identity());
  EXPECT_TRUE(cone.tilt_saturated);
  EXPECT_NEAR(std::acos(cone.thrust_direction.z()), 0.3, 1e-12);
  EXPECT_NEAR(std::atan2(cone.thrust_direction.y(), cone.thrust_direction.x()),
              std::atan2(1.0, 3.0), 1e-12);
  EXPECT_NEAR(cone.acceleration_d.head<2>().norm(), kG * std::tan(0.3), 1e-12);
  EXPECT_NEAR(cone.thrust * cone.thrust_direction.z(), kMass * kG, 1e-9);  // vertical kept
  l.tilt = 0.5;
  l.mode = SaturationMode::kPerAxis;
  const RotationCommand pa = RotationMatrixPositionController::fromAcceleration(
      a, 0.0, plant(), l, RotationConstruction::kLargeAngleEuler, BranchSelection::kHeading,
      Eigen::Matrix3d::Identity());
  EXPECT_NEAR(pa.acceleration_d.y(), 3.0, 1e-12);
  // Thrust clamp.
  l.thrust_max = 50.0;
  const RotationCommand f = RotationMatrixPositionController::fromAcceleration(
      Eigen::Vector3d(0, 0, 5.0), 0.0, plant(), l, RotationConstruction::kSmallAngle,
      BranchSelection::kHeading, Eigen::Matrix3d::Identity());
  EXPECT_DOUBLE_EQ(f.thrust, 50.0);
  EXPECT_TRUE(f.thrust_saturated);
}
