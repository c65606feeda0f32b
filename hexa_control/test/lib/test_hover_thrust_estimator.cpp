// Hover-thrust estimator: convergence to the true mass from a wrong model (+-30 %), the motor-lag
// model, the steady-state time constant and its independence of the sampling rate, every gate,
// the innovation gate and its recovery, clamping, non-finite input, reset, validation; and the
// thrust loop using the estimate (feed-forward, off = model mass).
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include "hexa_control/hover_thrust_estimator.h"
#include "hexa_control/stages.h"
#include "hexa_control/thrust_loop.h"

using namespace hexa_control;

namespace {

constexpr double kMass = 6.08;  // kg, hexa_x_paper
constexpr double kG = 9.81;
constexpr double kTm = 0.02;  // s
constexpr double kDt = 0.001;
const HoverThrustModel kModel{kMass, kG, kTm};

// A vertical point mass with a first-order thrust lag: the command of step k-1 reaches state k.
struct Vertical {
  double mass;
  double tm = kTm;
  double efficiency = 1.0;  // thrust delivered per thrust commanded
  double thrust = 0.0;      // N, delivered
  double force = 0.0;       // N, external vertical force
  double tilt_cosine = 1.0;
  double drag = 0.0;  // N/(m/s), vertical
  double vz = 0.0;    // m/s, held (a climb at constant speed)
  double acceleration() const {
    return (efficiency * thrust * tilt_cosine + force - drag * vz) / mass - kG;
  }
  // Thrust after one step with `command` held (exact first-order step).
  void step(double command, double dt) {
    const double a = tm > 0.0 ? std::exp(-dt / tm) : 0.0;
    thrust = a * thrust + (1.0 - a) * command;
  }
};

HoverThrustInput measured(const Vertical& v) {
  HoverThrustInput in;
  in.vertical_acceleration = v.acceleration();
  in.tilt_cosine = v.tilt_cosine;
  in.vertical_velocity = v.vz;
  return in;
}

// Flies `steps` steps: the command is `command(k)` (N); returns the last gate.
template <class Command>
HoverThrustGate fly(HoverThrustEstimator& e, Vertical& v, int steps, Command command,
                    double dt = kDt) {
  HoverThrustGate gate = HoverThrustGate::kUpdated;
  for (int k = 0; k < steps; ++k) {
    gate = e.update(measured(v), dt);
    const double t = command(k);
    e.setCommand(t, false);
    v.step(t, dt);
  }
  return gate;
}

// Hover command of a loop that uses the estimate: m_eff g / tilt, plus a ripple so that the
// thrust moves (a constant command would hide a wrong lag model).
auto hoverCommand(const HoverThrustEstimator& e, double ripple = 0.0) {
  return [&e, ripple](int k) {
    return e.feedForwardMass() * kG * (1.0 + ripple * std::sin(k * 0.02));
  };
}

// A converged estimator flying `true_mass`, its thrust settled.
HoverThrustEstimator converged(Vertical& v, const HoverThrustGains& g = HoverThrustGains()) {
  HoverThrustEstimator e(kModel, g);
  v.thrust = kMass * kG;
  fly(e, v, 10000, hoverCommand(e));
  return e;
}

}  // namespace

TEST(HoverThrustEstimator, StartsAtTheModelMass) {
  HoverThrustEstimator e(kModel);
  EXPECT_DOUBLE_EQ(e.mass(), kMass);
  EXPECT_DOUBLE_EQ(e.feedForwardMass(), kMass);
  HoverThrustGains off;
  off.enabled = false;
  HoverThrustEstimator e2(kModel, off);
  EXPECT_DOUBLE_EQ(e2.feedForwardMass(), kMass);
}

TEST(HoverThrustEstimator, ConvergesToTheTrueMassFromWrongModels) {
  for (double ratio : {0.7, 0.85, 1.0, 1.15, 1.3}) {
    Vertical v{kMass * ratio};
    HoverThrustEstimator e(kModel);
    v.thrust = kMass * kG;  // the vehicle starts at the model's hover thrust
    // 3 s of flight with a 10 % thrust ripple (the loop moving).
    fly(e, v, 3000, hoverCommand(e, 0.1));
    EXPECT_NEAR(e.mass() / v.mass, 1.0, 1e-3) << "ratio " << ratio;
    EXPECT_EQ(e.refusedInnovations(), 0u) << "ratio " << ratio;
    // Within 1 s (warm-up 0.1 s, then the initial covariance lets it converge fast).
    HoverThrustEstimator e1(kModel);
    Vertical v1{kMass * ratio};
    v1.thrust = kMass * kG;
    fly(e1, v1, 1000, hoverCommand(e1, 0.1));
    EXPECT_NEAR(e1.mass() / v1.mass, 1.0, 0.01) << "ratio " << ratio;
  }
}

TEST(HoverThrustEstimator, MotorLagModelKeepsTheEstimateThroughThrustSteps) {
  // Exact mass: thrust steps of +-40 % every 0.2 s. With the lag model the estimate stays put;
  // a model without the lag (T_m = 0) reads the delay as a mass change.
  Vertical v{kMass};
  HoverThrustEstimator with(kModel);
  HoverThrustEstimator without(HoverThrustModel{kMass, kG, 0.0});
  Vertical v2{kMass};
  v.thrust = v2.thrust = 0.6 * kMass * kG;  // settled at the first command
  double worst_with = 0.0, worst_without = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double t = kMass * kG * (1.0 + ((k / 200) % 2 ? 0.4 : -0.4));
    with.update(measured(v), kDt);
    without.update(measured(v2), kDt);
    with.setCommand(t, false);
    without.setCommand(t, false);
    v.step(t, kDt);
    v2.step(t, kDt);
    worst_with = std::max(worst_with, std::abs(with.mass() / kMass - 1.0));
    worst_without = std::max(worst_without, std::abs(without.mass() / kMass - 1.0));
  }
  EXPECT_LT(worst_with, 1e-9);
  EXPECT_GT(worst_without, 0.01);
}

TEST(HoverThrustEstimator, VerticalDragIsNotReadAsMass) {
  // A 2 m/s climb against hexa_x_paper's k_W = 0.35 N/(m/s): with the drag in the model the
  // estimate stays at the mass; without it the 0.7 N read as 1.2 % more mass.
  for (double model_drag : {0.35, 0.0}) {
    Vertical v{kMass};
    v.drag = 0.35;
    v.vz = 2.0;
    HoverThrustEstimator e(HoverThrustModel{kMass, kG, kTm, model_drag});
    v.thrust = kMass * kG;
    fly(e, v, 5000, hoverCommand(e));
    if (model_drag > 0.0)
      EXPECT_NEAR(e.mass() / kMass, 1.0, 1e-6);
    else
      EXPECT_NEAR(e.mass() / kMass, 1.0 + 0.7 / (kMass * kG), 2e-3);
  }
}

TEST(HoverThrustEstimator, SteadyStateTimeConstantAndSamplingRate) {
  // After convergence, a small change of the true mass (1 %, inside the gate) is followed with
  // the time constant of the settings, at 1 kHz and at 250 Hz alike.
  for (double dt : {0.001, 0.004}) {
    for (double tau : {0.2, 0.5}) {
      HoverThrustGains g;
      g.time_constant = tau;
      Vertical v{kMass};
      HoverThrustEstimator e(kModel, g);
      v.thrust = kMass * kG;
      fly(e, v, static_cast<int>(20.0 / dt), hoverCommand(e), dt);
      v.mass = kMass * 1.01;
      const double k0 = 1.0 / kMass, k1 = 1.0 / v.mass;
      const int n = static_cast<int>(std::round(tau / dt));
      fly(e, v, n, hoverCommand(e), dt);
      // One time constant: 1 - 1/e of the way (a first-order filter), within 10 %.
      const double done = (1.0 / e.mass() - k0) / (k1 - k0);
      EXPECT_NEAR(done, 1.0 - std::exp(-1.0), 0.06) << "dt " << dt << " tau " << tau;
    }
  }
}

TEST(HoverThrustEstimator, NoUpdateOnTheGroundClippedTiltedStaleOrUnusableDt) {
  Vertical v{kMass * 1.3};
  v.thrust = kMass * kG;
  HoverThrustEstimator e(kModel);
  // Warm-up: no update before 3 T_m = 0.06 s of thrust history.
  EXPECT_EQ(e.update(measured(v), kDt), HoverThrustGate::kNoThrustHistory);
  for (int k = 0; k < 55; ++k) {
    e.setCommand(kMass * kG, false);
    EXPECT_EQ(e.update(measured(v), kDt), HoverThrustGate::kNoThrustHistory) << k;
  }
  HoverThrustInput ground = measured(v);
  ground.on_ground = true;
  for (int k = 0; k < 10; ++k) EXPECT_EQ(e.update(ground, kDt), HoverThrustGate::kOnGround);
  HoverThrustInput in = measured(v);
  in.state_stale = true;
  EXPECT_EQ(e.update(in, kDt), HoverThrustGate::kStale);
  for (double dt : {0.0, -kDt, std::numeric_limits<double>::quiet_NaN(),
                    std::numeric_limits<double>::infinity()})
    EXPECT_EQ(e.update(measured(v), dt), HoverThrustGate::kUnusableDt) << dt;
  in = measured(v);
  in.tilt_cosine = 0.7;  // 45 deg
  EXPECT_EQ(e.update(in, kDt), HoverThrustGate::kTilt);
  e.setCommand(kMass * kG, true);
  EXPECT_EQ(e.update(measured(v), kDt), HoverThrustGate::kClipped);
  EXPECT_DOUBLE_EQ(e.mass(), kMass);
  // Then it learns.
  e.setCommand(kMass * kG, false);
  EXPECT_EQ(e.update(measured(v), kDt), HoverThrustGate::kUpdated);
  EXPECT_GT(e.mass(), kMass);

  // No thrust (a vehicle idling on its pad that the ground flag missed) says nothing.
  HoverThrustEstimator idle(kModel);
  Vertical parked{kMass * 1.3};
  for (int k = 0; k < 200; ++k) {
    idle.setCommand(0.0, false);
    idle.update(measured(parked), kDt);
  }
  EXPECT_EQ(idle.update(measured(parked), kDt), HoverThrustGate::kClipped);
  EXPECT_DOUBLE_EQ(idle.mass(), kMass);
}

TEST(HoverThrustEstimator, AGapRestartsTheThrustHistory) {
  Vertical v{kMass};
  HoverThrustEstimator e = converged(v);
  EXPECT_EQ(e.update(measured(v), 0.2), HoverThrustGate::kUnusableDt);  // > max_dt
  e.setCommand(kMass * kG, false);
  EXPECT_EQ(e.update(measured(v), kDt), HoverThrustGate::kNoThrustHistory);
  e.setCommand(kMass * kG, false);
  EXPECT_EQ(fly(e, v, 100, hoverCommand(e)), HoverThrustGate::kUpdated);
}

TEST(HoverThrustEstimator, InnovationGateRefusesAPushAndLearnsALastingChange) {
  Vertical v{kMass};
  HoverThrustEstimator e = converged(v);
  const double m0 = e.mass();
  // A vertical push of 30 N (5 m/s^2) for 0.1 s: refused, the estimate does not move.
  v.force = 30.0;
  EXPECT_EQ(fly(e, v, 100, hoverCommand(e)), HoverThrustGate::kInnovation);
  EXPECT_EQ(e.refusedInnovations(), 100u);
  EXPECT_DOUBLE_EQ(e.mass(), m0);
  v.force = 0.0;
  EXPECT_EQ(fly(e, v, 10, hoverCommand(e)), HoverThrustGate::kUpdated);
  EXPECT_NEAR(e.mass(), m0, 1e-9);
  // A lasting loss of 25 % thrust (a rotor fault, a payload): refused for recovery_time, then
  // the covariance is re-inflated and the effective mass m / 0.75 is learnt.
  v.efficiency = 0.75;
  fly(e, v, 400, hoverCommand(e));
  EXPECT_DOUBLE_EQ(e.mass(), m0);
  fly(e, v, 2000, hoverCommand(e));
  EXPECT_NEAR(e.mass(), kMass / 0.75, 0.01 * kMass);
}

TEST(HoverThrustEstimator, EstimateIsClampedToTheMassRange) {
  for (double ratio : {0.2, 5.0}) {
    Vertical v{kMass * ratio};
    HoverThrustGains g;
    g.innovation_gate = 1e6;  // let every sample through
    HoverThrustEstimator e(kModel, g);
    v.thrust = kMass * kG;
    fly(e, v, 3000, hoverCommand(e));
    EXPECT_NEAR(e.mass(), kMass * (ratio < 1.0 ? g.mass_ratio_min : g.mass_ratio_max), 1e-9);
  }
}

TEST(HoverThrustEstimator, NonFiniteInputNeverReachesTheEstimate) {
  Vertical v{kMass * 1.2};
  HoverThrustEstimator e = converged(v);
  const double m0 = e.mass();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf}) {
    HoverThrustInput in = measured(v);
    in.vertical_acceleration = bad;
    EXPECT_EQ(e.update(in, kDt), HoverThrustGate::kNonFinite);
    in = measured(v);
    in.tilt_cosine = bad;
    EXPECT_EQ(e.update(in, kDt), HoverThrustGate::kNonFinite);
    in = measured(v);
    in.vertical_velocity = bad;
    EXPECT_EQ(e.update(in, kDt), HoverThrustGate::kNonFinite);
  }
  EXPECT_EQ(e.nonfiniteInputs(), 9u);
  e.setCommand(nan, false);  // a bad command: counted, the thrust history restarts
  EXPECT_EQ(e.nonfiniteInputs(), 10u);
  EXPECT_EQ(e.update(measured(v), kDt), HoverThrustGate::kNoThrustHistory);
  EXPECT_DOUBLE_EQ(e.mass(), m0);
  EXPECT_TRUE(std::isfinite(e.mass()) && std::isfinite(e.variance()));
  EXPECT_EQ(e.status(HoverThrustGate::kNonFinite, true).refused, 10u);
}

TEST(HoverThrustEstimator, ResetAndGainChanges) {
  Vertical v{kMass * 1.3};
  HoverThrustEstimator e = converged(v);
  EXPECT_NEAR(e.mass(), kMass * 1.3, 1e-3);
  HoverThrustGains g = e.gains();
  g.time_constant = 2.0;
  g.enabled = false;
  e.setGains(g);  // keeps the estimate
  EXPECT_NEAR(e.mass(), kMass * 1.3, 1e-3);
  EXPECT_DOUBLE_EQ(e.feedForwardMass(), kMass);
  g.mass_ratio_max = 1.2;  // tighter bounds clamp the estimate at once
  e.setGains(g);
  EXPECT_DOUBLE_EQ(e.mass(), kMass * 1.2);
  e.reset();
  EXPECT_DOUBLE_EQ(e.mass(), kMass);
  EXPECT_EQ(e.update(measured(v), kDt), HoverThrustGate::kNoThrustHistory);
}

TEST(HoverThrustEstimator, ValidatesModelAndGains) {
  EXPECT_THROW(HoverThrustEstimator(HoverThrustModel{0.0, kG, kTm}), std::invalid_argument);
  EXPECT_THROW(HoverThrustEstimator(HoverThrustModel{kMass, -1.0, kTm}), std::invalid_argument);
  EXPECT_THROW(HoverThrustEstimator(HoverThrustModel{kMass, kG, -0.01}), std::invalid_argument);
  EXPECT_THROW(HoverThrustEstimator(HoverThrustModel{kMass, kG, kTm, -0.1}), std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  HoverThrustEstimator e(kModel);
  auto bad = [&](auto change) {
    HoverThrustGains g;
    change(g);
    EXPECT_THROW(e.setGains(g), std::invalid_argument);
  };
  bad([](HoverThrustGains& g) { g.time_constant = 0.0; });
  bad([&](HoverThrustGains& g) { g.time_constant = nan; });
  bad([](HoverThrustGains& g) { g.noise = -1.0; });
  bad([](HoverThrustGains& g) { g.innovation_gate = 0.0; });
  bad([](HoverThrustGains& g) { g.min_tilt_cosine = 1.5; });
  bad([](HoverThrustGains& g) { g.mass_ratio_min = 1.1; });
  bad([](HoverThrustGains& g) { g.mass_ratio_max = 0.9; });
  bad([](HoverThrustGains& g) { g.recovery_time = 0.0; });
  bad([](HoverThrustGains& g) { g.max_dt = 0.0; });
  EXPECT_TRUE(e.enabled());  // the refused gains left the old ones
  HoverThrustGains g;
  EXPECT_NO_THROW(HoverThrustEstimator::validate(g));
  g.noise = 0.0;
  EXPECT_THROW(HoverThrustEstimator::validate(g), std::invalid_argument);
}

TEST(ThrustLoop, FeedForwardUsesTheEstimatedMassAndTheModelMassWhenOff) {
  // A hover at the altitude command on a plant 30 % heavier: after convergence the PID's
  // thrust is m_eff g (its integral is bounded at 0.3 m/s^2, it could not trim this).
  AltitudeModel model{kMass, kG, kTm};
  for (bool enabled : {true, false}) {
    ThrustLoop loop(model);
    HoverThrustGains g;
    g.enabled = enabled;
    loop.setHoverThrustGains(g);
    Vertical v{kMass * 1.3};
    v.thrust = kMass * kG;
    double thrust = 0.0;
    for (int k = 0; k < 3000; ++k) {
      AltitudeInput in;
      in.altitude_cmd = 1.0;
      in.altitude = 1.0;  // held (the test checks the feed-forward, not the altitude dynamics)
      in.vertical_acceleration = v.acceleration();
      std::optional<AltitudeOutput> out;
      thrust = loop.update(ThrustSource::kAltitude, 0.0, in, kDt, out);
      loop.commanded(thrust, out->saturated);
      v.step(thrust, kDt);
    }
    const HoverThrustStatus s = loop.hoverThrust();
    EXPECT_NEAR(s.mass, kMass * 1.3, 1e-3 * kMass);  // it estimates either way
    EXPECT_EQ(s.active, enabled);
    EXPECT_NEAR(thrust, (enabled ? kMass * 1.3 : kMass) * kG, 1e-2) << enabled;
  }
}

TEST(ThrustLoop, DirectThrustIsNotActiveButStillEstimates) {
  ThrustLoop loop(AltitudeModel{kMass, kG, kTm});
  Vertical v{kMass * 0.7};
  v.thrust = kMass * kG * 0.7;
  for (int k = 0; k < 2000; ++k) {
    AltitudeInput in;
    in.vertical_acceleration = v.acceleration();
    std::optional<AltitudeOutput> out;
    const double t = loop.update(ThrustSource::kDirect, kMass * kG * 0.7, in, kDt, out);
    EXPECT_FALSE(out.has_value());
    loop.commanded(t, false);
    v.step(t, kDt);
  }
  EXPECT_FALSE(loop.hoverThrust().active);
  EXPECT_NEAR(loop.hoverThrust().mass, kMass * 0.7, 1e-3 * kMass);
}

TEST(AttitudeStage, SwitchingTheEstimatorLiveIsBumpless) {
  // A vertical plant 30 % heavier than the model, flown by the attitude stage's altitude loop
  // (level, altitude command = measured altitude integrated here). After 2 s the estimator is
  // switched off, after 4 s on again: at each switch the thrust is continuous (the stage's
  // bumpless fade, bumpless_time 0.05 s) and then moves to the new law's thrust.
  const AltitudeModel model{kMass, kG, kTm};
  AttitudeSettings s;
  s.altitude.thrust_max = 4.0 * kMass * kG;
  AttitudeStage stage(model, 4.0 * kMass * kG, s);
  Vertical v{kMass * 1.3};
  v.thrust = kMass * kG;
  double z = 1.0, vz = 0.0, last = kMass * kG;
  double worst_jump = 0.0, z_off = 0.0;
  for (int k = 0; k < 6000; ++k) {
    std::optional<AttitudeSettings> pending;
    if (k == 2000 || k == 4000) {
      s.hover_thrust.enabled = k == 4000;
      pending = s;
    }
    AttitudeStageInput in;
    in.thrust.altitude.altitude_cmd = 1.0;
    in.thrust.altitude.altitude = z;
    in.thrust.altitude.vertical_velocity = vz;
    in.thrust.altitude.vertical_acceleration = v.acceleration();
    const AttitudeStageOutput out = stage.step(in, kDt, pending);
    EXPECT_TRUE(out.settings_error.empty());
    const double thrust = out.y(3);
    if (k == 2000 || k == 4000) worst_jump = std::max(worst_jump, std::abs(thrust - last));
    if (k == 3999) z_off = z;
    EXPECT_EQ(out.hover_thrust.active, k < 2000 || k >= 4000) << k;
    // The plant: thrust lag, then the point mass (semi-implicit Euler is enough here).
    const double a = v.acceleration();
    vz += a * kDt;
    z += vz * kDt;
    v.step(thrust, kDt);
    last = thrust;
  }
  // Continuous at the switch: no more than one step's ordinary change (the loop is settled).
  EXPECT_LT(worst_jump, 0.05);  // measured 0.002 N
  // Off: the model-mass feed-forward, trimmed by the bounded integral only (0.3 m/s^2): the
  // vehicle sinks towards 1 - (0.3 g - 0.3) / K_p = 0.34 m. On again: back to the command.
  std::printf("jump at the switches %.4f N, z %.3f m after 2 s off, %.4f m 2 s after on\n",
              worst_jump, z_off, z);
  EXPECT_LT(z_off, 0.6);
  EXPECT_NEAR(z, 1.0, 0.02);
}
