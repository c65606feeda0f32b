// Analytic tests of the multirotor plant (issue 2, "Must show").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "hexa_model/multirotor_plant.h"
#include "hexa_model/rotation.h"
#include "hexa_model/vehicle_params_io.h"

using namespace hexa_model;

namespace {

VehicleParams airframe(const std::string& name) {
  return loadVehicleParams(std::string(HEXA_CONFIG_DIR) + "/" + name + ".yaml");
}

PlantState inAir(double z = 10.0) {
  PlantState s;
  s.position = Eigen::Vector3d(1.0, -2.0, z);
  return s;
}

std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3e", x);
  return buf;
}

PlantOptions noDrag() {
  PlantOptions o;
  o.drag = false;
  return o;
}

void switchOffAllRotors(MultirotorPlant& plant) {
  for (int i = 0; i < plant.params().numRotors(); ++i) plant.setRotorEfficiency(i, 0.0);
}

}  // namespace

TEST(Plant, HoverTrimGivesZeroAcceleration) {
  for (const char* name : {"hexa_x_paper", "hexa_plus_lecture", "quad_x"}) {
    SCOPED_TRACE(name);
    const VehicleParams p = airframe(name);
    PlantOptions o;
    o.ideal_motors = true;
    MultirotorPlant plant(p, o);
    const double w_hover = std::sqrt(p.mass * p.gravity / (p.numRotors() * p.thrust_coefficient));
    EXPECT_DOUBLE_EQ(hoverRotorSpeed(p), w_hover);
    PlantState s = inAir();
    s.rotor_speeds = Eigen::VectorXd::Constant(p.numRotors(), w_hover);
    plant.reset(s);
    plant.setRotorSpeedCommand(s.rotor_speeds);
    EXPECT_LT(plant.accelerationWorld().norm(), 1e-12);
    EXPECT_LT(plant.bodyTorque().norm(), 1e-12);
    for (int k = 0; k < 2000; ++k) plant.step();
    EXPECT_LT((plant.state().position - s.position).norm(), 1e-9);
    EXPECT_LT(plant.state().angular_velocity.norm(), 1e-12);
    EXPECT_FALSE(plant.state().on_ground);
  }
}

TEST(Plant, PaperHoverSpeed) {
  EXPECT_NEAR(hoverRotorSpeed(airframe("hexa_x_paper")), 3795.65, 0.01);
}

TEST(Plant, FreeFallWithoutAndWithDrag) {
  const VehicleParams p = airframe("hexa_x_paper");
  {
    MultirotorPlant plant(p, noDrag());
    plant.reset(inAir(100.0));
    switchOffAllRotors(plant);
    EXPECT_NEAR(plant.accelerationWorld().z(), -p.gravity, 1e-12);
    for (int k = 0; k < 2000; ++k) plant.step();  // 2 s
    EXPECT_NEAR(plant.state().time, 2.0, 1e-12);
    EXPECT_EQ(plant.state().step, 2000u);
    EXPECT_NEAR(plant.state().velocity.z(), -2.0 * p.gravity, 1e-9);
    EXPECT_NEAR(plant.state().position.z(), 100.0 - 0.5 * p.gravity * 4.0, 1e-9);
    EXPECT_NEAR(plant.state().position.x(), 1.0, 1e-12);
  }
  {
    // Linear drag k_W along body z (level): v(t) = -(m g / k)(1 - exp(-k t / m)).
    MultirotorPlant plant(p);
    plant.reset(inAir(100.0));
    switchOffAllRotors(plant);
    for (int k = 0; k < 2000; ++k) plant.step();
    const double k_w = p.linear_drag.z(), m = p.mass, t = 2.0;
    const double v = -(m * p.gravity / k_w) * (1.0 - std::exp(-k_w * t / m));
    const double z =
        100.0 - (m * p.gravity / k_w) * (t - (m / k_w) * (1.0 - std::exp(-k_w * t / m)));
    EXPECT_NEAR(plant.state().velocity.z(), v, 1e-10);
    EXPECT_NEAR(plant.state().position.z(), z, 1e-10);
  }
}

TEST(Plant, VerticalThrustStepIdealMotors) {
  const VehicleParams p = airframe("hexa_x_paper");
  PlantOptions o = noDrag();
  o.ideal_motors = true;
  MultirotorPlant plant(p, o);
  const double w = 1.1 * hoverRotorSpeed(p);
  PlantState s = inAir();
  s.rotor_speeds = Eigen::VectorXd::Constant(6, hoverRotorSpeed(p));
  plant.reset(s);
  plant.setRotorSpeedCommand(Eigen::VectorXd::Constant(6, w));
  const double a = (6.0 * p.thrust_coefficient * w * w - p.mass * p.gravity) / p.mass;
  EXPECT_NEAR(a, 0.21 * p.gravity, 1e-9);
  for (int k = 0; k < 1000; ++k) plant.step();
  EXPECT_NEAR(plant.state().velocity.z(), a * 1.0, 1e-10);
  EXPECT_NEAR(plant.state().position.z(), 10.0 + 0.5 * a, 1e-10);
  EXPECT_LT(plant.state().angular_velocity.norm(), 1e-12);
}

TEST(Plant, VerticalThrustStepThroughMotorLag) {
  // Throttle step from hover; w(t) = w_ss + (w0 - w_ss) e^(-t/T), and
  // v(t) = (c_T n / m) int w^2 dt - g t in closed form.
  const VehicleParams p = airframe("hexa_x_paper");
  PlantOptions o = noDrag();
  o.rotor_acceleration_torque = true;  // equal rotors: the reactions cancel in sum
  MultirotorPlant plant(p, o);
  const double w0 = hoverRotorSpeed(p);
  PlantState s = inAir();
  s.rotor_speeds = Eigen::VectorXd::Constant(6, w0);
  plant.reset(s);
  const double sigma = 0.7;
  plant.setThrottle(Eigen::VectorXd::Constant(6, sigma));
  const double ws = p.motor.gain * sigma + p.motor.bias, T = p.motor.time_constant, t = 0.1;
  for (int k = 0; k < 100; ++k) plant.step();
  const double d = w0 - ws;
  const double int_w2 = ws * ws * t + 2.0 * ws * d * T * (1.0 - std::exp(-t / T)) +
                        d * d * 0.5 * T * (1.0 - std::exp(-2.0 * t / T));
  const double v = 6.0 * p.thrust_coefficient * int_w2 / p.mass - p.gravity * t;
  EXPECT_NEAR(plant.state().velocity.z(), v, 1e-9 * std::abs(v) + 1e-12);
  EXPECT_NEAR(plant.state().rotor_speeds(0), ws + d * std::exp(-t / T), 1e-9);
  EXPECT_LT(plant.state().angular_velocity.norm(), 1e-9);
}

TEST(Plant, ConstantTorqueAboutEachAxis) {
  const VehicleParams p = airframe("hexa_x_paper");
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE(axis);
    MultirotorPlant plant(p, noDrag());
    plant.reset(inAir(1000.0));
    switchOffAllRotors(plant);
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();
    torque(axis) = 0.05;
    plant.setExternalWrench(Eigen::Vector3d::Zero(), torque);
    for (int k = 0; k < 1000; ++k) plant.step();  // 1 s
    // Principal axis: omega x I omega = 0, so omega = I^-1 tau t and the angle is alpha t^2 / 2.
    const double alpha = torque(axis) / p.inertia(axis, axis);
    Eigen::Vector3d omega_expected = Eigen::Vector3d::Zero();
    omega_expected(axis) = alpha;
    EXPECT_LT((plant.state().angular_velocity - omega_expected).norm(), 1e-12);
    const Eigen::AngleAxisd turned(plant.state().orientation);
    EXPECT_NEAR(turned.angle(), 0.5 * alpha, 1e-10);
    EXPECT_NEAR(std::abs(turned.axis()(axis)), 1.0, 1e-12);
    EXPECT_GT(turned.axis()(axis), 0.0);
    const Eigen::Vector3d euler = plant.state().eulerZYX();
    EXPECT_NEAR(euler(axis), 0.5 * alpha, 1e-10);  // single-axis rotation: that Euler angle
  }
}

TEST(Plant, RotorTorquesMatchPaperEquation5) {
  // Paper eq. (5) with Hexa-X numbering: roll row = FLU tau_x, yaw row = FLU tau_z and the
  // pitch row (positive nose up) = -tau_y.
  const VehicleParams p = airframe("hexa_x_paper");
  const double L = 0.5, cT = p.thrust_coefficient, cQ = p.torque_coefficient,
               s3 = std::sqrt(3.0) / 2.0;
  Eigen::Matrix<double, 3, 6> eq5;
  eq5 << -L * cT, L * cT, 0.5 * L * cT, -0.5 * L * cT, -0.5 * L * cT, 0.5 * L * cT,  //
      0, 0, s3 * L * cT, -s3 * L * cT, s3 * L * cT, -s3 * L * cT,                    //
      cQ, -cQ, cQ, -cQ, -cQ, cQ;
  const Eigen::Matrix<double, 6, 1> w(3000.0, 3500.0, 3900.0, 4100.0, 3700.0, 3300.0);
  const Eigen::Vector3d paper = eq5 * w.cwiseProduct(w);
  const RotorWrench rw = rotorWrench(w, p);
  EXPECT_NEAR(rw.torque.x(), paper(0), 1e-12);
  EXPECT_NEAR(-rw.torque.y(), paper(1), 1e-12);
  EXPECT_NEAR(rw.torque.z(), paper(2), 1e-14);
  EXPECT_NEAR(rw.thrust, cT * w.squaredNorm(), 1e-12);
  // The plant applies it: a landed-free vehicle at rest with these speeds and drag off.
  PlantOptions o = noDrag();
  o.ideal_motors = true;
  MultirotorPlant plant(p, o);
  PlantState s = inAir();
  s.rotor_speeds = w;
  plant.reset(s);
  plant.setRotorSpeedCommand(w);
  EXPECT_LT((plant.bodyTorque() - rw.torque).norm(), 1e-14);
  // Efficiency scales a rotor's thrust and drag torque.
  plant.setRotorEfficiency(0, 0.5);
  Eigen::VectorXd eff = Eigen::VectorXd::Ones(6);
  eff(0) = 0.5;
  EXPECT_LT((plant.bodyTorque() - rotorWrench(w, p, eff).torque).norm(), 1e-14);
  EXPECT_NEAR(rotorWrench(w, p, eff).thrust, rw.thrust - 0.5 * cT * w(0) * w(0), 1e-12);
}

TEST(Plant, GyroscopicTorqueSignIsEquation4) {
  const VehicleParams p = airframe("hexa_x_paper");
  const Eigen::Matrix<double, 6, 1> w(3000.0, 3500.0, 3900.0, 4100.0, 3700.0, 3300.0);
  const double S = w(1) + w(3) + w(4) - w(0) - w(2) - w(5);  // omega2 + omega4 + omega5 - 1 - 3 - 6
  const Eigen::Vector3d omega(0.7, -1.3, 0.4);
  const double P = omega.x(), Q = omega.y(), Ir = p.rotor_inertia;
  const Eigen::Vector3d eq4(-Ir * Q * S, Ir * P * S, 0.0);
  EXPECT_TRUE(rotorGyroscopicTorque(omega, w, p).isApprox(eq4, 1e-14));
  EXPECT_GT(std::abs(S), 100.0);  // the test is not trivially zero
  // The plant includes exactly this term: rotors without thrust but spinning (efficiency 0).
  PlantOptions o = noDrag();
  o.ideal_motors = true;
  MultirotorPlant plant(p, o);
  PlantState s = inAir();
  s.rotor_speeds = w;
  s.angular_velocity = omega;
  plant.reset(s);
  plant.setRotorSpeedCommand(w);
  switchOffAllRotors(plant);
  const Eigen::Vector3d expected = eq4 - omega.cross(p.inertia * omega);
  EXPECT_TRUE(plant.bodyTorque().isApprox(expected, 1e-13));
}

TEST(Plant, RotorAccelerationReactionTorque) {
  const VehicleParams p = airframe("hexa_x_paper");
  for (bool with_reaction : {false, true}) {
    PlantOptions o = noDrag();
    o.rotor_acceleration_torque = with_reaction;
    MultirotorPlant plant(p, o);
    PlantState s = inAir();
    s.rotor_speeds = Eigen::VectorXd::Constant(6, 3000.0);
    plant.reset(s);
    switchOffAllRotors(plant);
    // Speed up only rotor 2 (CCW): its reaction pushes the body towards -z.
    Eigen::VectorXd throttle = Eigen::VectorXd::Constant(6, (3000.0 - p.motor.bias) / p.motor.gain);
    throttle(1) = 1.0;
    plant.setThrottle(throttle);
    const double w_dot = (p.motor.gain + p.motor.bias - 3000.0) / p.motor.time_constant;
    const double expected = with_reaction ? -p.rotor_inertia * w_dot : 0.0;
    EXPECT_NEAR(plant.bodyTorque().z(), expected, 1e-9);
  }
}

namespace {

// World angular momentum R (I omega + h) and rotational kinetic energy over 10 s, drag off.
void checkTorqueFree(const Eigen::VectorXd& rotor_speeds) {
  VehicleParams p = airframe("hexa_x_paper");
  // Full inertia with products of inertia, so the test covers the off-diagonal terms.
  p.inertia(0, 1) = p.inertia(1, 0) = 0.011;
  p.inertia(0, 2) = p.inertia(2, 0) = -0.007;
  p.inertia(1, 2) = p.inertia(2, 1) = 0.004;
  PlantOptions o = noDrag();
  o.ideal_motors = true;
  o.ground_contact = false;
  MultirotorPlant plant(p, o);
  PlantState s = inAir();
  s.orientation = quaternionFromEulerZYX({0.2, -0.1, 0.5});
  s.angular_velocity = Eigen::Vector3d(0.6, -0.8, 0.5);
  s.rotor_speeds = rotor_speeds;
  plant.reset(s);
  plant.setRotorSpeedCommand(rotor_speeds);
  switchOffAllRotors(plant);  // no thrust or drag torque, the rotors keep spinning
  double spin_sum = 0.0;
  for (int i = 0; i < 6; ++i) spin_sum += spinSign(p.rotors[i].spin) * rotor_speeds(i);
  const Eigen::Vector3d h(0.0, 0.0, p.rotor_inertia * spin_sum);
  auto momentum = [&](const PlantState& x) {
    return Eigen::Vector3d(x.orientation * (p.inertia * x.angular_velocity + h));
  };
  auto energy = [&](const PlantState& x) {
    return 0.5 * x.angular_velocity.dot(p.inertia * x.angular_velocity);
  };
  const Eigen::Vector3d L0 = momentum(plant.state());
  const double E0 = energy(plant.state());
  double worst_L = 0.0, worst_E = 0.0, worst_norm = 0.0;
  for (int k = 0; k < 10000; ++k) {
    plant.step();
    worst_L = std::max(worst_L, (momentum(plant.state()) - L0).norm() / L0.norm());
    worst_E = std::max(worst_E, std::abs(energy(plant.state()) - E0) / E0);
    worst_norm = std::max(worst_norm, std::abs(plant.state().orientation.norm() - 1.0));
  }
  EXPECT_LT(worst_L, 1e-9);
  EXPECT_LT(worst_E, 1e-9);
  EXPECT_LT(worst_norm, 1e-14);
  // It really rotated (many radians about a tumbling axis).
  EXPECT_GT(plant.state().time, 9.999);
  ::testing::Test::RecordProperty("worst_momentum_error", sci(worst_L));
  ::testing::Test::RecordProperty("worst_energy_error", sci(worst_E));
}

}  // namespace

TEST(Plant, TorqueFreeRotationConservesMomentumAndEnergy) {
  checkTorqueFree(Eigen::VectorXd::Zero(6));
}

TEST(Plant, TorqueFreeRotationWithSpinningRotorsConservesMomentumAndEnergy) {
  // CCW rotors faster than CW: net rotor angular momentum h != 0, gyroscopic term active.
  Eigen::VectorXd w(6);
  w << 2000.0, 4000.0, 2000.0, 4000.0, 4000.0, 2000.0;
  checkTorqueFree(w);
}

namespace {

PlantState manoeuvre(double dt, double duration) {
  const VehicleParams p = airframe("hexa_x_paper");
  PlantOptions o;
  o.dt = dt;
  o.ground_contact = false;
  MultirotorPlant plant(p, o);
  PlantState s = inAir();
  s.orientation = quaternionFromEulerZYX({0.3, -0.2, 1.0});
  s.velocity = Eigen::Vector3d(2.0, -1.0, 0.5);
  s.angular_velocity = Eigen::Vector3d(0.5, -0.4, 0.8);
  s.rotor_speeds = Eigen::VectorXd::Constant(6, 3500.0);
  plant.reset(s);
  Eigen::VectorXd throttle(6);
  throttle << 0.70, 0.55, 0.62, 0.66, 0.58, 0.72;  // motor transients, torques on every axis
  plant.setThrottle(throttle);
  plant.setExternalWrench(Eigen::Vector3d(0.3, -0.2, 0.1), Eigen::Vector3d(0.01, 0.02, -0.01));
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < steps; ++k) plant.step();
  return plant.state();
}

double stateError(const PlantState& a, const PlantState& b) {
  return (a.position - b.position).norm() + (a.velocity - b.velocity).norm() +
         a.orientation.angularDistance(b.orientation) +
         (a.angular_velocity - b.angular_velocity).norm();
}

}  // namespace

TEST(Plant, Rk4ConvergesWithFourthOrder) {
  const double T = 1.0;
  const PlantState reference = manoeuvre(1.0 / 8000.0, T);
  const double e1 = stateError(manoeuvre(1.0 / 125.0, T), reference);
  const double e2 = stateError(manoeuvre(1.0 / 250.0, T), reference);
  const double e3 = stateError(manoeuvre(1.0 / 500.0, T), reference);
  RecordProperty("rk4_errors_dt_8_4_2_ms", sci(e1) + " " + sci(e2) + " " + sci(e3));
  EXPECT_GT(e3, 1e-11);  // well above round-off, so the ratios mean something
  EXPECT_NEAR(e1 / e2, 16.0, 2.5);
  EXPECT_NEAR(e2 / e3, 16.0, 2.5);
}

TEST(Plant, QuaternionStaysUnit) {
  const VehicleParams p = airframe("quad_x");
  PlantOptions o;
  o.ground_contact = false;
  MultirotorPlant plant(p, o);
  PlantState s = inAir();
  s.angular_velocity = Eigen::Vector3d(8.0, -5.0, 12.0);  // fast tumbling
  plant.reset(s);
  plant.setThrottle(Eigen::Vector4d(0.9, 0.1, 0.5, 0.3));
  double worst = 0.0;
  for (int k = 0; k < 5000; ++k) {
    plant.step();
    worst = std::max(worst, std::abs(plant.state().orientation.norm() - 1.0));
    ASSERT_TRUE(plant.state().position.allFinite());
  }
  EXPECT_LT(worst, 1e-14);
}

TEST(Plant, RestsOnTheGroundWithoutJitter) {
  const VehicleParams p = airframe("hexa_x_paper");
  MultirotorPlant plant(p);  // default: on the ground at the origin
  EXPECT_TRUE(plant.state().on_ground);
  // 95 % of hover thrust, with a strong roll/yaw differential: the ground holds it level.
  const double sigma = (0.95 * hoverRotorSpeed(p) - p.motor.bias) / p.motor.gain;
  Eigen::VectorXd throttle = Eigen::VectorXd::Constant(6, sigma);
  throttle(0) -= 0.05;
  throttle(1) += 0.04;
  plant.setThrottle(throttle);
  for (int k = 0; k < 3000; ++k) {
    plant.step();
    ASSERT_EQ(plant.state().position.z(), 0.0);
    ASSERT_EQ(plant.state().velocity.norm(), 0.0);
    ASSERT_EQ(plant.state().angular_velocity.norm(), 0.0);
    ASSERT_TRUE(plant.state().on_ground);
  }
  EXPECT_EQ(plant.accelerationWorld(), Eigen::Vector3d::Zero());
  EXPECT_TRUE(plant.state().orientation.isApprox(Eigen::Quaterniond::Identity(), 0.0));
}

TEST(Plant, TakesOffWhenThrustExceedsWeight) {
  const VehicleParams p = airframe("hexa_x_paper");
  PlantOptions o;
  o.ideal_motors = true;
  o.drag = false;
  MultirotorPlant plant(p, o);
  PlantState s;
  s.orientation = quaternionFromEulerZYX({0.0, 0.0, 2.0});
  plant.reset(s);
  const double w = 1.05 * hoverRotorSpeed(p);
  plant.setRotorSpeedCommand(Eigen::VectorXd::Constant(6, w));
  for (int k = 0; k < 1000; ++k) plant.step();
  const double a = (6.0 * p.thrust_coefficient * w * w) / p.mass - p.gravity;
  EXPECT_FALSE(plant.state().on_ground);
  EXPECT_NEAR(plant.state().position.z(), 0.5 * a, 1e-9);
  EXPECT_NEAR(plant.state().eulerZYX().z(), 2.0, 1e-12);
}

TEST(Plant, LandsWithoutFallingThroughOrBouncing) {
  const VehicleParams p = airframe("hexa_x_paper");
  MultirotorPlant plant(p);
  PlantState s = inAir(2.0);
  s.orientation = quaternionFromEulerZYX({0.4, -0.3, -1.0});  // tilted touchdown
  s.velocity = Eigen::Vector3d(1.0, 0.0, -3.0);
  plant.reset(s);
  plant.setThrottle(Eigen::VectorXd::Constant(6, 0.3));  // below hover
  bool landed = false;
  for (int k = 0; k < 3000; ++k) {
    plant.step();
    ASSERT_GE(plant.state().position.z(), 0.0);
    if (landed) {
      ASSERT_TRUE(plant.state().on_ground);  // never bounces off again
      ASSERT_EQ(plant.state().velocity.norm(), 0.0);
    }
    landed = landed || plant.state().on_ground;
  }
  EXPECT_TRUE(landed);
  const Eigen::Vector3d e = plant.state().eulerZYX();
  EXPECT_NEAR(e.x(), 0.0, 1e-15);  // set level by the landing gear, not flipped
  EXPECT_NEAR(e.y(), 0.0, 1e-15);
}

TEST(Plant, GroundContactCanBeSwitchedOff) {
  const VehicleParams p = airframe("hexa_x_paper");
  PlantOptions o;
  o.ground_contact = false;
  MultirotorPlant plant(p, o);
  EXPECT_FALSE(plant.state().on_ground);
  for (int k = 0; k < 100; ++k) plant.step();
  EXPECT_LT(plant.state().position.z(), 0.0);
}

TEST(Plant, BadInputThrowsAndLeavesStateUntouched) {
  const VehicleParams p = airframe("hexa_x_paper");
  MultirotorPlant plant(p);
  EXPECT_THROW(plant.setThrottle(Eigen::VectorXd::Zero(4)), std::invalid_argument);
  Eigen::VectorXd bad = Eigen::VectorXd::Constant(6, 0.5);
  bad(3) = std::nan("");
  EXPECT_THROW(plant.setThrottle(bad), std::invalid_argument);
  EXPECT_THROW(plant.setRotorSpeedCommand(bad), std::invalid_argument);
  EXPECT_THROW(plant.setExternalWrench(Eigen::Vector3d(INFINITY, 0, 0), Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(plant.setRotorEfficiency(6, 0.5), std::out_of_range);
  EXPECT_THROW(plant.setRotorEfficiency(0, 1.5), std::invalid_argument);
  PlantState s;
  s.position.x() = std::nan("");
  EXPECT_THROW(plant.reset(s), std::invalid_argument);
  PlantState wrong;
  wrong.rotor_speeds = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(plant.reset(wrong), std::invalid_argument);
  EXPECT_EQ(plant.throttle(), Eigen::VectorXd::Zero(6));
  EXPECT_TRUE(plant.state().position.allFinite());
  PlantOptions o;
  o.dt = 0.0;
  EXPECT_THROW(MultirotorPlant(p, o), std::invalid_argument);
  VehicleParams missing = p;
  missing.mass = kUnset;
  EXPECT_THROW(MultirotorPlant{missing}, std::invalid_argument);
}
