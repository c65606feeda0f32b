// Inner DI loop (eqs. 18-20) and adaptive vector (eqs. 21-23) against the real plant with an
// exact model and ideal motors, plus unit checks of the gyroscopic term, adaptation freeze,
// bounds and the dt rules.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include <hexa_allocation/control_allocator.h>
#include <hexa_model/multirotor_plant.h>
#include <hexa_model/vehicle_params_io.h>

#include "hexa_control/rate_di.h"
#include "hexa_control/vehicle_model.h"

using namespace hexa_control;

namespace {

hexa_model::VehicleParams paper() {
  return hexa_model::loadVehicleParams(std::string(HEXA_CONFIG_DIR) + "/hexa_x_paper.yaml");
}

struct IdealRun {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> error, v_ad;
  int saturated_steps = 0;
};

// Exact model, ideal motors (no lag, no rotor acceleration torque), no drag, no ground, hover
// thrust; rate command `cmd` from t = 0, optional body torque disturbance.
// Steps whose torque the allocation could not deliver are counted (IdealRun::saturated_steps).
IdealRun flyIdeal(const RateDiGains& gains, const Eigen::Vector3d& cmd, double duration,
                  const Eigen::Vector3d& disturbance = Eigen::Vector3d::Zero()) {
  const hexa_model::VehicleParams p = paper();
  hexa_model::PlantOptions po;
  po.ideal_motors = true;
  po.drag = false;
  po.ground_contact = false;
  po.rotor_acceleration_torque = false;
  hexa_model::MultirotorPlant plant(p, po);
  hexa_model::PlantState s0;
  s0.position.z() = 10.0;
  s0.rotor_speeds = Eigen::VectorXd::Constant(p.numRotors(), hexa_model::hoverRotorSpeed(p));
  plant.reset(s0);
  plant.setExternalWrench(Eigen::Vector3d::Zero(), disturbance);
  auto alloc = hexa_allocation::makeAllocator("pseudo_inverse", p);
  RateModel model = rateModelFromVehicle(p);
  model.actuator_time_constant = 0.0;  // exact model of ideal motors: no actuator lag
  RateDi ctrl(model, gains);
  IdealRun run;
  double previous = plant.state().time;
  const int n = static_cast<int>(std::lround(duration / po.dt));
  for (int k = 0; k <= n; ++k) {
    const auto& s = plant.state();
    RateInput in;
    in.rate_cmd = cmd;
    in.rate = s.angular_velocity;
    in.rotor_speeds = s.rotor_speeds;
    const RateOutput out = ctrl.update(in, s.time - previous);
    previous = s.time;
    run.t.push_back(s.time);
    run.error.push_back(out.rate_error);
    run.v_ad.push_back(out.v_ad);
    const auto ar = alloc->allocate(
        Eigen::Vector4d(p.mass * p.gravity, out.torque(0), out.torque(1), out.torque(2)));
    if (ar.axis_saturated[1] || ar.axis_saturated[2] || ar.axis_saturated[3]) ++run.saturated_steps;
    plant.setRotorSpeedCommand(ar.rotor_speeds);
    plant.step();
  }
  return run;
}

// Time constant of e(t) = e0 exp(-t/tau) by least squares on ln|e| over e in [e_hi, e_lo] e0.
double fitTimeConstant(const IdealRun& r, int axis, double t_from) {
  const double e0 = r.error.front()(axis);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (size_t k = 0; k < r.t.size(); ++k) {
    const double ratio = r.error[k](axis) / e0;
    if (r.t[k] < t_from || ratio > 0.9 || ratio < 0.02) continue;
    const double x = r.t[k], y = std::log(ratio);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return -1.0 / slope;
}

}  // namespace

TEST(RateDi, RateErrorFollowsTheDesignedFirstOrderDynamics) {
  // Steps on all three axes at once (so omega x I omega and the gyroscopic term are active):
  // each error decays with tau = (1 + K_d)/K_p within 1 %.
  const RateDiGains g;                          // defaults
  const Eigen::Vector3d cmd(0.3, -0.25, 0.03);  // yaw: within the c_Q authority (~1.2 N m)
  for (bool adaptive : {false, true}) {
    RateDiGains gains = g;
    gains.adaptive_enabled = adaptive;  // reference-model adaptation: v_ad stays ~0 (exact model)
    const IdealRun r = flyIdeal(gains, cmd, 0.4);
    ASSERT_EQ(r.saturated_steps, 0);  // ideal actuators: every torque delivered
    for (int i = 0; i < 3; ++i) {
      const double tau = (1.0 + g.kd(i)) / g.kp(i);
      const double fitted = fitTimeConstant(r, i, 0.005);
      std::printf("adaptive %d axis %d: designed tau %.5f s, measured %.5f s (%.3f %%)\n", adaptive,
                  i, tau, fitted, 100.0 * (fitted / tau - 1.0));
      EXPECT_NEAR(fitted / tau, 1.0, 0.01) << "axis " << i;
      // Trajectory within 1 % of the step of the designed exponential (after 5 steps, once the
      // one-step derivative delay has died out).
      double worst = 0.0;
      for (size_t k = 5; k < r.t.size(); ++k)
        worst = std::max(worst, std::abs(r.error[k](i) - cmd(i) * std::exp(-r.t[k] / tau)));
      EXPECT_LT(worst, 0.01 * std::abs(cmd(i))) << "axis " << i;
    }
    if (adaptive) {
      for (const auto& v : r.v_ad) EXPECT_LT(v.norm(), 0.01);
    }
  }
}

TEST(RateDi, DerivativeFilterShiftsThePoleAsDocumented) {
  // With T_f the error obeys T_f s^2 + (1 + K_d + K_p T_f) s + K_p = 0: dominant root.
  RateDiGains g;
  g.adaptive_enabled = false;
  g.derivative_filter_time_constant = 0.005;
  const IdealRun r = flyIdeal(g, Eigen::Vector3d(0.2, 0.2, 0.04), 0.5);
  ASSERT_EQ(r.saturated_steps, 0);
  for (int i = 0; i < 3; ++i) {
    const double tf = g.derivative_filter_time_constant, kp = g.kp(i), kd = g.kd(i);
    const double b = 1.0 + kd + kp * tf;
    const double dominant = (-b + std::sqrt(b * b - 4.0 * tf * kp)) / (2.0 * tf);
    const double fitted = fitTimeConstant(r, i, 0.05);
    std::printf("T_f axis %d: predicted tau %.5f s, measured %.5f s\n", i, -1.0 / dominant, fitted);
    EXPECT_NEAR(fitted * -dominant, 1.0, 0.02) << "axis " << i;
  }
}

TEST(RateDi, AdaptiveVectorConvergesToTheDisturbanceOverInertia) {
  const hexa_model::VehicleParams p = paper();
  const Eigen::Vector3d d(0.5, -0.4, 0.3);  // N m, body (yaw within the c_Q authority)
  const Eigen::Vector3d expected = p.inertia.inverse() * d;
  for (AdaptationError source :
       {AdaptationError::kReferenceModel, AdaptationError::kTrackingError}) {
    RateDiGains g;
    g.adaptation_error = source;
    const IdealRun r = flyIdeal(g, Eigen::Vector3d(0.1, 0.0, -0.02), 2.0, d);
    EXPECT_EQ(r.saturated_steps, 0);
    const Eigen::Vector3d v_ad = r.v_ad.back();
    std::printf("v_ad = (%.5f %.5f %.5f), I^-1 d = (%.5f %.5f %.5f) rad/s^2\n", v_ad(0), v_ad(1),
                v_ad(2), expected(0), expected(1), expected(2));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(v_ad(i), expected(i), 0.01 * std::abs(expected(i))) << "axis " << i;
      EXPECT_LT(std::abs(r.error.back()(i)), 1e-4) << "axis " << i;
    }
  }
  // Without adaptation the same disturbance leaves the steady-state error I^-1 d / K_p.
  RateDiGains off;
  off.adaptive_enabled = false;
  const IdealRun r = flyIdeal(off, Eigen::Vector3d(0.1, 0.0, -0.02), 2.0, d);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(r.error.back()(i), -expected(i) / off.kp(i),
                0.02 * std::abs(expected(i) / off.kp(i)));
}

TEST(RateDi, L1LawEstimatesTheDisturbanceFasterWithoutDisturbingSteps) {
  // The L1-style law (rate_di.h): with an exact model the estimate stays ~0 through commanded
  // steps (what is left is the change of omega x I omega within a step, which the controller
  // holds), and a constant disturbance is estimated as I^-1 d through C(s) alone: within 2 %
  // after the Butterworth's settling time, ~4 / (0.707 2 pi f_c) = 0.09 s at 10 Hz, against
  // 0.36 s for the integrating law at gamma 300.
  const hexa_model::VehicleParams p = paper();
  RateDiGains l1;
  l1.adaptation_law = AdaptationLaw::kL1;
  l1.l1_filter_cutoff = 10.0;
  const Eigen::Vector3d cmd(0.3, -0.25, 0.03);
  const IdealRun steps = flyIdeal(l1, cmd, 0.4);
  ASSERT_EQ(steps.saturated_steps, 0);
  double worst_v_ad = 0.0;
  for (const auto& v : steps.v_ad) worst_v_ad = std::max(worst_v_ad, v.norm());
  std::printf("L1, exact model, rate steps: max |v_ad| %.3g rad/s^2\n", worst_v_ad);
  EXPECT_LT(worst_v_ad, 0.004);  // measured 0.0026 rad/s^2, with steps demanding up to 12
  for (int i = 0; i < 3; ++i) {
    const double tau = (1.0 + l1.kd(i)) / l1.kp(i);
    EXPECT_NEAR(fitTimeConstant(steps, i, 0.005) / tau, 1.0, 0.01) << "axis " << i;
  }

  const Eigen::Vector3d d(0.5, -0.4, 0.3);  // N m
  const Eigen::Vector3d expected = p.inertia.inverse() * d;
  auto settle = [&](const IdealRun& r, int i) {  // last time |v_ad - I^-1 d| > 2 %
    double t = 0.0;
    for (size_t k = 0; k < r.t.size(); ++k)
      if (std::abs(r.v_ad[k](i) - expected(i)) > 0.02 * std::abs(expected(i))) t = r.t[k];
    return t;
  };
  const IdealRun fast = flyIdeal(l1, Eigen::Vector3d::Zero(), 2.0, d);
  const IdealRun slow = flyIdeal(RateDiGains(), Eigen::Vector3d::Zero(), 2.0, d);
  ASSERT_EQ(fast.saturated_steps, 0);
  for (int i = 0; i < 3; ++i) {
    const double t_l1 = settle(fast, i), t_stable = settle(slow, i);
    std::printf("axis %d: v_ad within 2 %% of I^-1 d after %.3f s (l1, 10 Hz), %.3f s (stable)\n",
                i, t_l1, t_stable);
    EXPECT_NEAR(fast.v_ad.back()(i), expected(i), 1e-3 * std::abs(expected(i)));
    EXPECT_LT(t_l1, 0.1);  // measured 0.095 s (stable law: 0.364-0.378 s)
    EXPECT_LT(t_l1, 0.3 * t_stable);
    EXPECT_LT(std::abs(fast.error.back()(i)), 1e-6);
  }
}

TEST(RateDi, L1LawSwitchesInBumplesslyAndFreezesOnSaturation) {
  RateDi ctrl(rateModelFromVehicle(paper()));
  RateInput in;
  in.rate = Eigen::Vector3d(0.01, -0.02, 0.005);
  for (int k = 0; k < 200; ++k) ctrl.update(in, 0.001);  // the integrating law moves v_ad
  const Eigen::Vector3d before = ctrl.adaptiveVector();
  ASSERT_GT(before.norm(), 0.0);
  RateDiGains g = ctrl.gains();
  g.adaptation_law = AdaptationLaw::kL1;
  ctrl.setGains(g);
  const RateOutput first = ctrl.update(in, 0.001);
  EXPECT_LT((first.v_ad - before).norm(), 1e-12);  // continues from the v_ad in force
  in.axis_saturated = {true, false, false};
  in.rate(0) += 0.01;  // an unexplained acceleration on the saturated axis
  const RateOutput held = ctrl.update(in, 0.001);
  EXPECT_TRUE(held.adaptation_frozen[0]);
  EXPECT_EQ(held.v_ad(0), first.v_ad(0));
  g.l1_filter_cutoff = 0.0;
  EXPECT_THROW(ctrl.setGains(g), std::invalid_argument);
}

TEST(RateDi, PrintedAdaptationSignDiverges) {
  // Linear analysis of eq. (23) with the printed law: s^2 + K_p s - gamma has a positive root.
  const RateDiGains g;
  for (int i = 0; i < 3; ++i) {
    const double kp = g.kp(i) / (1.0 + g.kd(i)), gamma = g.gamma(i) / (1.0 + g.kd(i));
    EXPECT_GT((-kp + std::sqrt(kp * kp + 4.0 * gamma)) / 2.0, 0.0);
  }
  // And in flight: same disturbance, printed sign: the adaptive vector runs to its bound
  // instead of to I^-1 d, and the rate error grows instead of vanishing.
  const Eigen::Vector3d d(0.5, -0.4, 0.3);
  RateDiGains printed;
  printed.adaptation_law = AdaptationLaw::kPrinted;
  printed.adaptation_error = AdaptationError::kTrackingError;  // eq. (23) exactly
  const IdealRun r = flyIdeal(printed, Eigen::Vector3d(0.1, 0.0, -0.02), 1.0, d);
  RateDiGains stable;
  stable.adaptation_error = AdaptationError::kTrackingError;
  const IdealRun s = flyIdeal(stable, Eigen::Vector3d(0.1, 0.0, -0.02), 1.0, d);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::abs(r.v_ad.back()(i)), printed.v_ad_limit(i), 1e-9) << "axis " << i;
    EXPECT_GT(std::abs(r.error.back()(i)), 100.0 * std::abs(s.error.back()(i))) << "axis " << i;
  }
}

TEST(RateDi, GyroscopicTermUsesTheMeasuredRotorSpeedsAndMatchesThePlant) {
  const hexa_model::VehicleParams p = paper();
  RateDiGains g;
  g.adaptive_enabled = false;
  RateDi ctrl(rateModelFromVehicle(p), g);
  RateInput in;
  in.rate = Eigen::Vector3d(0.4, -0.3, 0.2);
  in.rate_cmd = in.rate;  // e2 = 0, derivative 0 at the first call: tau = -I F2 only
  in.rotor_speeds.resize(6);
  in.rotor_speeds << 3000, 4200, 3900, 3500, 3600, 4100;
  const RateOutput out = ctrl.update(in, 0.001);
  const Eigen::Vector3d rigid = in.rate.cross(p.inertia * in.rate);
  const Eigen::Vector3d gyro_plant = hexa_model::rotorGyroscopicTorque(in.rate, in.rotor_speeds, p);
  EXPECT_TRUE(out.gyro_compensated);
  EXPECT_GT(gyro_plant.norm(), 1e-3);  // not the always-zero omega x omega trap
  EXPECT_LT((out.torque - (rigid - gyro_plant)).norm(), 1e-12);
  // Wrong-size rotor speeds: term omitted and reported.
  RateDi ctrl2(rateModelFromVehicle(p), g);
  in.rotor_speeds.resize(4);
  const RateOutput out2 = ctrl2.update(in, 0.001);
  EXPECT_FALSE(out2.gyro_compensated);
  EXPECT_LT((out2.torque - rigid).norm(), 1e-12);
}

namespace {
RateDi unitController(RateDiGains g = RateDiGains()) {
  RateModel m;
  m.inertia = Eigen::Vector3d(0.3, 0.3, 0.6).asDiagonal();
  return RateDi(m, g);
}
}  // namespace

TEST(RateDi, AdaptationFreezesOnSaturatedAxesAndStaleStates) {
  RateDiGains g;
  g.adaptation_error = AdaptationError::kTrackingError;
  RateDi ctrl = unitController(g);
  RateInput in;
  in.rate_cmd = Eigen::Vector3d(0.1, 0.1, 0.1);
  ctrl.update(in, 0.0);  // first call: memory
  in.axis_saturated = {{false, true, false}};
  const RateOutput out = ctrl.update(in, 0.001);
  EXPECT_FALSE(out.adaptation_frozen[0]);
  EXPECT_TRUE(out.adaptation_frozen[1]);
  EXPECT_NEAR(out.v_ad(0), -g.gamma(0) * 0.1 * 0.001, 1e-12);  // stable law: -gamma e dt
  EXPECT_DOUBLE_EQ(out.v_ad(1), 0.0);
  in.axis_saturated = {{false, false, false}};
  in.state_stale = true;
  const RateOutput stale = ctrl.update(in, 0.001);
  EXPECT_TRUE(stale.adaptation_frozen[0] && stale.adaptation_frozen[1] &&
              stale.adaptation_frozen[2]);
  EXPECT_EQ(stale.v_ad, out.v_ad);
}

TEST(RateDi, UnusableDtNeitherIntegratesNorSpikesTheDerivative) {
  RateDiGains g;
  g.adaptation_error = AdaptationError::kTrackingError;
  RateDi ctrl = unitController(g);
  RateInput in;
  in.rate_cmd = Eigen::Vector3d(0.2, 0.0, 0.0);
  ctrl.update(in, 0.0);
  const Eigen::Vector3d v_ad = ctrl.update(in, 0.001).v_ad;
  for (double dt : {0.0, -0.001, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const RateOutput out = ctrl.update(in, dt);
    EXPECT_EQ(out.v_ad, v_ad) << dt;
    EXPECT_TRUE(out.v_pd.allFinite() && out.torque.allFinite()) << dt;
  }
  // A gap (dt > max_dt) with a rate jump: derivative restarts at zero, no integration.
  in.rate = Eigen::Vector3d(1.0, -1.0, 0.5);
  const RateOutput gap = ctrl.update(in, 5.0);
  EXPECT_EQ(gap.v_ad, v_ad);
  EXPECT_EQ(gap.rate_error_derivative, Eigen::Vector3d::Zero());
  // Normal step afterwards: derivative of the (unchanged) rate is zero, integration resumes.
  const RateOutput next = ctrl.update(in, 0.001);
  EXPECT_EQ(next.rate_error_derivative, Eigen::Vector3d::Zero());
  EXPECT_NE(next.v_ad, v_ad);
}

TEST(RateDi, AdaptiveVectorIsBoundedAndCanBeResetOrSwitchedOff) {
  RateDiGains g;
  g.adaptation_error = AdaptationError::kTrackingError;
  g.v_ad_limit = Eigen::Vector3d(0.5, 0.5, 0.2);
  RateDi ctrl = unitController(g);
  RateInput in;
  in.rate = Eigen::Vector3d(1.0, -1.0, 1.0);  // constant error -1, +1, -1
  ctrl.update(in, 0.0);
  for (int k = 0; k < 1000; ++k) ctrl.update(in, 0.001);
  EXPECT_DOUBLE_EQ(ctrl.adaptiveVector()(0), 0.5);
  EXPECT_DOUBLE_EQ(ctrl.adaptiveVector()(1), -0.5);
  EXPECT_DOUBLE_EQ(ctrl.adaptiveVector()(2), 0.2);
  // Changing gains keeps v_ad (no jump), a tighter bound projects it.
  g.kp = Eigen::Vector3d::Constant(10.0);
  ctrl.setGains(g);
  EXPECT_DOUBLE_EQ(ctrl.adaptiveVector()(0), 0.5);
  g.v_ad_limit(0) = 0.1;
  ctrl.setGains(g);
  EXPECT_DOUBLE_EQ(ctrl.adaptiveVector()(0), 0.1);
  ctrl.resetAdaptation();
  EXPECT_EQ(ctrl.adaptiveVector(), Eigen::Vector3d::Zero());
  for (int k = 0; k < 10; ++k) ctrl.update(in, 0.001);
  EXPECT_NE(ctrl.adaptiveVector(), Eigen::Vector3d::Zero());
  g.adaptive_enabled = false;
  ctrl.setGains(g);
  EXPECT_EQ(ctrl.adaptiveVector(), Eigen::Vector3d::Zero());
  EXPECT_EQ(ctrl.update(in, 0.001).v_ad, Eigen::Vector3d::Zero());
}

TEST(RateDi, InvalidModelGainsAndInputsAreRefused) {
  RateModel m;
  m.inertia << 0.3, 0.1, 0, 0, 0.3, 0, 0, 0, 0.6;  // not symmetric
  EXPECT_THROW(RateDi bad(m), std::invalid_argument);
  m.inertia = Eigen::Vector3d(0.3, -0.3, 0.6).asDiagonal();
  EXPECT_THROW(RateDi bad(m), std::invalid_argument);
  m.inertia = Eigen::Vector3d(0.3, 0.3, 0.6).asDiagonal();
  m.spin = Eigen::VectorXd::Constant(6, 0.5);
  EXPECT_THROW(RateDi bad(m), std::invalid_argument);
  RateDi ctrl = unitController();
  RateDiGains g;
  g.kp(0) = 0.0;
  EXPECT_THROW(ctrl.setGains(g), std::invalid_argument);
  g = RateDiGains();
  g.gamma(2) = -1.0;
  EXPECT_THROW(ctrl.setGains(g), std::invalid_argument);
  g = RateDiGains();
  g.derivative_filter_time_constant = std::nan("");
  EXPECT_THROW(ctrl.setGains(g), std::invalid_argument);
  EXPECT_DOUBLE_EQ(ctrl.gains().kp(0), RateDiGains().kp(0));
  RateInput in;
  in.rate(1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ctrl.update(in, 0.001), std::invalid_argument);
}
