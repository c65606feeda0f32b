// The .cfg defaults must be the library's documented defaults (README "Live tuning"): a drift
// between cfg/*.cfg and the gains structs would make `dynparam get` and the code disagree about
// what "default" means. No ROS master needed (the generated Config defaults are static data).
#include <gtest/gtest.h>

#include "hexa_control/AttitudeConfig.h"
#include "hexa_control/PositionConfig.h"
#include "hexa_control/RateConfig.h"
#include "hexa_control/altitude_pid.h"
#include "hexa_control/attitude_di.h"
#include "hexa_control/euler_pid.h"
#include "hexa_control/position_control.h"
#include "hexa_control/rate_di.h"

using namespace hexa_control;

namespace {

template <class Config>
void expectAltitudeDefaults(const Config& c) {
  const AltitudeGains a;
  EXPECT_DOUBLE_EQ(c.altitude_K_p, a.kp);
  EXPECT_DOUBLE_EQ(c.altitude_K_i, a.ki);
  EXPECT_DOUBLE_EQ(c.altitude_K_d, a.kd);
  EXPECT_DOUBLE_EQ(c.altitude_integral_limit, a.integral_limit);
  EXPECT_DOUBLE_EQ(c.max_climb_acceleration, a.max_climb_acceleration);
  EXPECT_DOUBLE_EQ(c.max_descent_acceleration, a.max_descent_acceleration);
  EXPECT_DOUBLE_EQ(c.min_tilt_cosine, a.min_tilt_cosine);
  EXPECT_DOUBLE_EQ(c.thrust_min, a.thrust_min);
}

}  // namespace

TEST(CfgDefaults, RateMatchesLibrary) {
  const RateConfig c = RateConfig::__getDefault__();
  const RateDiGains d;
  EXPECT_EQ(c.controller, "di");
  EXPECT_DOUBLE_EQ(c.K_p_roll, d.kp(0));
  EXPECT_DOUBLE_EQ(c.K_p_pitch, d.kp(1));
  EXPECT_DOUBLE_EQ(c.K_p_yaw, d.kp(2));
  EXPECT_DOUBLE_EQ(c.K_d_roll, d.kd(0));
  EXPECT_DOUBLE_EQ(c.K_d_pitch, d.kd(1));
  EXPECT_DOUBLE_EQ(c.K_d_yaw, d.kd(2));
  EXPECT_DOUBLE_EQ(c.derivative_filter, d.derivative_filter_time_constant);
  EXPECT_EQ(c.gyro_compensation, d.gyro_compensation);
  EXPECT_EQ(c.adaptive, d.adaptive_enabled);
  EXPECT_EQ(c.adaptation_law, d.adaptation_law == AdaptationLaw::kStable ? "stable" : "printed");
  EXPECT_EQ(c.adaptation_error, d.adaptation_error == AdaptationError::kReferenceModel
                                    ? "reference_model"
                                    : "tracking_error");
  EXPECT_FALSE(c.reset_adaptive);
  EXPECT_DOUBLE_EQ(c.gamma_roll, d.gamma(0));
  EXPECT_DOUBLE_EQ(c.gamma_pitch, d.gamma(1));
  EXPECT_DOUBLE_EQ(c.gamma_yaw, d.gamma(2));
  EXPECT_DOUBLE_EQ(c.v_ad_limit_roll, d.v_ad_limit(0));
  EXPECT_DOUBLE_EQ(c.v_ad_limit_pitch, d.v_ad_limit(1));
  EXPECT_DOUBLE_EQ(c.v_ad_limit_yaw, d.v_ad_limit(2));
  const RatePidGains p;
  EXPECT_DOUBLE_EQ(c.pid_K_p_roll, p.kp(0));
  EXPECT_DOUBLE_EQ(c.pid_K_p_pitch, p.kp(1));
  EXPECT_DOUBLE_EQ(c.pid_K_p_yaw, p.kp(2));
  EXPECT_DOUBLE_EQ(c.pid_K_i_roll, p.ki(0));
  EXPECT_DOUBLE_EQ(c.pid_K_i_pitch, p.ki(1));
  EXPECT_DOUBLE_EQ(c.pid_K_i_yaw, p.ki(2));
  EXPECT_DOUBLE_EQ(c.pid_K_d_roll, p.kd(0));
  EXPECT_DOUBLE_EQ(c.pid_K_d_pitch, p.kd(1));
  EXPECT_DOUBLE_EQ(c.pid_K_d_yaw, p.kd(2));
  EXPECT_DOUBLE_EQ(c.pid_derivative_filter, p.derivative_filter_time_constant);
  EXPECT_DOUBLE_EQ(c.pid_integral_limit_roll, p.integral_limit(0));
  EXPECT_DOUBLE_EQ(c.pid_integral_limit_pitch, p.integral_limit(1));
  EXPECT_DOUBLE_EQ(c.pid_integral_limit_yaw, p.integral_limit(2));
  expectAltitudeDefaults(c);
  // Every library default lies inside the .cfg bounds (else the server would clamp it at start).
  const RateConfig lo = RateConfig::__getMin__(), hi = RateConfig::__getMax__();
  for (double v : {c.K_p_roll, c.K_p_yaw}) {
    EXPECT_GE(v, lo.K_p_roll);
    EXPECT_LE(v, hi.K_p_roll);
  }
  EXPECT_LE(d.gamma.maxCoeff(), hi.gamma_roll);
}

TEST(CfgDefaults, AttitudeMatchesLibrary) {
  const AttitudeConfig c = AttitudeConfig::__getDefault__();
  const AttitudeDiGains d;
  const EulerPidAttitudeGains p;
  EXPECT_EQ(c.controller, "di");
  EXPECT_DOUBLE_EQ(c.K_phi, d.bandwidth(0));
  EXPECT_DOUBLE_EQ(c.K_theta, d.bandwidth(1));
  EXPECT_DOUBLE_EQ(c.K_psi, d.bandwidth(2));
  EXPECT_EQ(c.euler_rate_feedforward, d.euler_rate_feedforward);
  EXPECT_DOUBLE_EQ(c.pid_K_phi, p.k_theta(0));
  EXPECT_DOUBLE_EQ(c.pid_K_theta, p.k_theta(1));
  EXPECT_DOUBLE_EQ(c.pid_K_psi, p.k_theta(2));
  EXPECT_EQ(c.pid_euler_rate_feedforward, p.euler_rate_feedforward);
  // One set of rate limits serves both laws: their library defaults must agree.
  EXPECT_EQ(d.rate_limit, p.rate_limit);
  EXPECT_DOUBLE_EQ(c.rate_limit_roll, d.rate_limit(0));
  EXPECT_DOUBLE_EQ(c.rate_limit_pitch, d.rate_limit(1));
  EXPECT_DOUBLE_EQ(c.rate_limit_yaw, d.rate_limit(2));
  expectAltitudeDefaults(c);
}

TEST(CfgDefaults, PositionMatchesLibrary) {
  const PositionConfig c = PositionConfig::__getDefault__();
  const CascadeGains k;
  EXPECT_DOUBLE_EQ(c.position_p_xy, k.position_p(0));
  EXPECT_DOUBLE_EQ(c.position_p_xy, k.position_p(1));
  EXPECT_DOUBLE_EQ(c.position_p_z, k.position_p(2));
  EXPECT_DOUBLE_EQ(c.velocity_p_xy, k.velocity_p(0));
  EXPECT_DOUBLE_EQ(c.velocity_p_xy, k.velocity_p(1));
  EXPECT_DOUBLE_EQ(c.velocity_p_z, k.velocity_p(2));
  EXPECT_DOUBLE_EQ(c.velocity_i_xy, k.velocity_i(0));
  EXPECT_DOUBLE_EQ(c.velocity_i_xy, k.velocity_i(1));
  EXPECT_DOUBLE_EQ(c.velocity_i_z, k.velocity_i(2));
  EXPECT_DOUBLE_EQ(c.velocity_d_xy, k.velocity_d(0));
  EXPECT_DOUBLE_EQ(c.velocity_d_xy, k.velocity_d(1));
  EXPECT_DOUBLE_EQ(c.velocity_d_z, k.velocity_d(2));
  EXPECT_DOUBLE_EQ(c.integral_limit, k.integral_limit);
  EXPECT_DOUBLE_EQ(c.derivative_cutoff, k.derivative_cutoff);
  EXPECT_EQ(c.tilt_compensation, k.tilt_compensation);
  const TraditionalPidGains t;
  EXPECT_DOUBLE_EQ(c.pd_kp_xy, t.kp(0));
  EXPECT_DOUBLE_EQ(c.pd_kp_xy, t.kp(1));
  EXPECT_DOUBLE_EQ(c.pd_kp_z, t.kp(2));
  EXPECT_DOUBLE_EQ(c.pd_kd_xy, t.kd(0));
  EXPECT_DOUBLE_EQ(c.pd_kd_xy, t.kd(1));
  EXPECT_DOUBLE_EQ(c.pd_kd_z, t.kd(2));
  EXPECT_EQ(c.tilt_compensation, t.tilt_compensation);  // one switch serves both laws
}
