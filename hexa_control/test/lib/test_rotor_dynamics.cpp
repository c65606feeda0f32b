// The rate stage's rotor-dynamics term (rotor_dynamics.h) against the real plant and allocation,
// and the INDI law's pieces (rate_indi.h).
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <hexa_allocation/control_allocator.h>
#include <hexa_model/multirotor_plant.h>
#include <hexa_model/vehicle_params_io.h>

#include "hexa_control/rate_indi.h"
#include "hexa_control/rotor_dynamics.h"
#include "hexa_control/vehicle_model.h"

using namespace hexa_control;

namespace {

hexa_model::VehicleParams airframe(const std::string& name) {
  return hexa_model::loadVehicleParams(std::string(HEXA_CONFIG_DIR) + "/" + name + ".yaml");
}

// One plant step from hover (rotors at hover speed, at rest) with the mixer's answer to the yaw
// demand `mixer_yaw`: the mean yaw torque the body got over the step (I_zz dr / dt), N m.
double yawTorqueOverOneStep(const hexa_model::VehicleParams& p, double mixer_yaw) {
  const double dt = 0.001;
  hexa_model::PlantOptions o;
  o.dt = dt;
  o.drag = false;
  o.ground_contact = false;
  hexa_model::MultirotorPlant plant(p, o);
  hexa_model::PlantState s;
  s.rotor_speeds = Eigen::VectorXd::Constant(p.numRotors(), hexa_model::hoverRotorSpeed(p));
  plant.reset(s);
  auto alloc = hexa_allocation::makeAllocator("pseudo_inverse", p);
  const auto a = alloc->allocate(Eigen::Vector4d(p.mass * p.gravity, 0.0, 0.0, mixer_yaw));
  plant.setRotorSpeedCommand(a.rotor_speeds);
  plant.step();
  return p.inertia(2, 2) * plant.state().angular_velocity.z() / dt;
}

}  // namespace

// The body gets the total yaw torque asked for within the step; without the term it gets between
// rho and rho + 1 times as much (the rotors' reaction torque plus the drag torque's own rise).
// Measured: hexa_x_paper 0.2981 N m asked, 0.2983 got (+0.07 %; rho 36.5, without the term
// 10.97 N m); hexa_plus_lecture +0.50 % (rho 8.5); quad_x +0.57 % (rho 7.1). The rest is the
// drag torque's rise within the step and the linearisation of w^2 (rotor_dynamics.h).
TEST(YawReactionInversion, TheBodyGetsTheYawTorqueAskedForWithinTheStep) {
  for (const char* name : {"hexa_x_paper", "hexa_plus_lecture", "quad_x"}) {
    const auto p = airframe(name);
    const RateModel m = rateModelFromVehicle(p);
    const YawReactionInversion inversion(m);
    const Eigen::VectorXd hover =
        Eigen::VectorXd::Constant(p.numRotors(), hexa_model::hoverRotorSpeed(p));
    const double asked = 0.2 * 3.0 * p.torque_coefficient * p.motor.speed_max * p.motor.speed_max;
    const YawReactionOutput out = inversion.mixerTorque(asked, hover, 0.001);
    ASSERT_TRUE(out.applied) << name;
    EXPECT_NEAR(out.drag_torque, 0.0, 1e-9) << name;  // balanced rotors at hover
    const double got = yawTorqueOverOneStep(p, out.mixer_torque);
    const double without = yawTorqueOverOneStep(p, asked);
    std::printf("%s: asked %.4f N m, got %.4f N m (rho %.1f); without the term %.4f N m\n", name,
                asked, got, out.gain, without);
    EXPECT_NEAR(got / asked, 1.0, 0.007) << name;
    EXPECT_GT(without / asked, out.gain) << name;
    EXPECT_LT(without / asked, out.gain + 1.0) << name;
    EXPECT_GT(out.gain, 5.0) << name;
  }
}

TEST(YawReactionInversion, UnusableInputPassesTheDemandThrough) {
  const RateModel m = rateModelFromVehicle(airframe("hexa_x_paper"));
  const YawReactionInversion inversion(m);
  const Eigen::VectorXd ok = Eigen::VectorXd::Constant(6, 3800.0);
  Eigen::VectorXd nan = ok;
  nan(2) = std::nan("");
  for (const auto& [speeds, dt] : {std::pair<Eigen::VectorXd, double>{Eigen::VectorXd(), 0.001},
                                   {Eigen::VectorXd::Constant(4, 3800.0), 0.001},
                                   {nan, 0.001},
                                   {ok, 0.0},
                                   {ok, -0.001},
                                   {ok, std::nan("")}}) {
    const YawReactionOutput out = inversion.mixerTorque(0.3, speeds, dt);
    EXPECT_FALSE(out.applied);
    EXPECT_EQ(out.mixer_torque, 0.3);
  }
  // A model without c_Q or I_r cannot invert anything.
  RateModel bare = m;
  bare.torque_coefficient = 0.0;
  EXPECT_FALSE(YawReactionInversion(bare).mixerTorque(0.3, ok, 0.001).applied);
  // Stopped rotors (on the ground): the speed floor keeps the gain finite.
  const YawReactionOutput stopped = inversion.mixerTorque(0.3, Eigen::VectorXd::Zero(6), 0.001);
  EXPECT_TRUE(std::isfinite(stopped.mixer_torque));
}

TEST(ButterworthLowPass, UnityAtDcAndMinus3dBAtTheCutoff) {
  ButterworthLowPass f;
  f.reset(Eigen::Vector3d::Constant(2.0));
  for (int k = 0; k < 10; ++k) f.filter(Eigen::Vector3d::Constant(2.0), 50.0, 0.001);
  EXPECT_NEAR(f.output()(0), 2.0, 1e-12);  // its steady state
  // A 50 Hz sine: amplitude 1/sqrt(2) once settled.
  f.reset(Eigen::Vector3d::Zero());
  double peak = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double y =
        f.filter(Eigen::Vector3d::Constant(std::sin(2 * M_PI * 50.0 * k * 0.001)), 50.0, 0.001)(0);
    if (k > 2000) peak = std::max(peak, std::abs(y));
  }
  EXPECT_NEAR(peak, 1.0 / std::sqrt(2.0), 0.01);
}

// INDI needs no model of what else acts on the body: against a rigid body with a constant unknown
// torque and an actuator that delivers the command within the step (the model source with
// T_m = 0), the rate error vanishes without an integrator, and the body's inertia may be off.
TEST(RateIndi, RejectsAnUnknownConstantTorqueWithoutAnIntegrator) {
  RateModel m = rateModelFromVehicle(airframe("hexa_x_paper"));
  m.actuator_time_constant = 0.0;
  RateIndiGains g;
  g.actuator_feedback = IndiActuatorFeedback::kModel;
  RateIndi indi(m, g);
  const Eigen::Matrix3d real_inertia = 1.3 * m.inertia;  // 30 % more than the model
  const Eigen::Vector3d disturbance(0.4, -0.3, 0.2);     // N m
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  RateInput in;
  in.rate_cmd = Eigen::Vector3d(0.2, -0.1, 0.3);
  for (int k = 0; k < 3000; ++k) {
    in.rate = rate;
    tau = indi.update(in, k == 0 ? std::nan("") : 0.001).torque;
    rate += 0.001 * real_inertia.inverse() * (tau + disturbance);
  }
  EXPECT_LT((rate - in.rate_cmd).norm(), 1e-6);
  // The torque it settles on cancels the disturbance.
  EXPECT_NEAR((tau + disturbance).norm(), 0.0, 1e-4);
  EXPECT_EQ(indi.name(), "indi");
}

TEST(RateIndi, RefusesBadGainsAndInput) {
  const RateModel m = rateModelFromVehicle(airframe("quad_x"));
  RateIndiGains g;
  g.filter_cutoff = 0.0;
  EXPECT_THROW(RateIndi(m, g), std::invalid_argument);
  g = RateIndiGains();
  g.kp(1) = -1.0;
  EXPECT_THROW(RateIndi(m, g), std::invalid_argument);
  RateIndi indi(m);
  RateInput in;
  in.rate(0) = std::nan("");
  EXPECT_THROW(indi.update(in, 0.001), std::invalid_argument);
}
