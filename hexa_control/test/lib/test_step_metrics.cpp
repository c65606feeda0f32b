// Metric definitions (step_metrics.h) against analytic responses.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "hexa_control/step_metrics.h"

using namespace hexa_control;

namespace {
void firstOrder(double tau, double amplitude, std::vector<double>& t, std::vector<double>& y) {
  for (int k = 0; k <= 4000; ++k) {
    t.push_back(k * 0.0005);
    const double s = t.back() - 0.5;
    y.push_back(s < 0 ? 0.0 : amplitude * (1.0 - std::exp(-s / tau)));
  }
}
}  // namespace

TEST(StepMetrics, FirstOrderRiseIsTauLn9AndSettlingIsTauLn50) {
  std::vector<double> t, y;
  firstOrder(0.05, -2.0, t, y);
  StepWindow w;
  w.t_step = 0.5;
  w.t_end = 2.0;
  w.target = -2.0;
  const StepMetrics m = computeStepMetrics(t, y, w);
  EXPECT_NEAR(m.rise_time, 0.05 * std::log(9.0), 1e-4);
  EXPECT_NEAR(m.settling_time, 0.05 * std::log(50.0), 1e-3);
  EXPECT_NEAR(m.overshoot_percent, 0.0, 1e-12);
  EXPECT_NEAR(m.steady_state_error_percent, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.initial, 0.0);
}

TEST(StepMetrics, SecondOrderOvershootMatchesTheAnalyticValue) {
  const double zeta = 0.5, wn = 20.0, wd = wn * std::sqrt(1 - zeta * zeta);
  std::vector<double> t, y;
  for (int k = 0; k <= 20000; ++k) {
    t.push_back(k * 1e-4);
    y.push_back(1.0 - std::exp(-zeta * wn * t.back()) *
                          (std::cos(wd * t.back()) +
                           zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t.back())));
  }
  StepWindow w;
  w.t_end = 2.0;
  w.target = 1.0;
  const StepMetrics m = computeStepMetrics(t, y, w);
  EXPECT_NEAR(m.overshoot_percent, 100.0 * std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta)),
              1e-2);
}

TEST(StepMetrics, SteadyStateErrorAndUnreachedRise) {
  std::vector<double> t, y;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(k * 0.01);
    y.push_back(k == 0 ? 0.0 : 0.5);  // stuck at half the step
  }
  StepWindow w;
  w.t_end = 1.0;
  w.target = 1.0;
  const StepMetrics m = computeStepMetrics(t, y, w);
  EXPECT_TRUE(std::isnan(m.rise_time));
  EXPECT_TRUE(std::isnan(m.settling_time));
  EXPECT_NEAR(m.steady_state_error, 0.5, 1e-12);
  EXPECT_NEAR(m.steady_state_error_percent, 50.0, 1e-9);
}

TEST(StepMetrics, CouplingPeakAndRecovery) {
  std::vector<double> t, y;
  for (int k = 0; k <= 1000; ++k) {
    t.push_back(k * 0.001);
    const double s = t.back() - 0.2;
    y.push_back(s < 0 ? 0.3 : 0.3 + 0.1 * std::exp(-s / 0.02) * std::sin(s / 0.02));
  }
  const CouplingMetrics c = computeCoupling(t, y, 0.2, 1.0, 0.3, 0.001);
  EXPECT_NEAR(c.peak, 0.1 * std::exp(-M_PI / 4) * std::sin(M_PI / 4), 1e-4);
  EXPECT_GT(c.recovery_time, 0.05);
  EXPECT_LT(c.recovery_time, 0.1);
  EXPECT_THROW(computeCoupling(t, std::vector<double>(3), 0, 1, 0, 0.1), std::invalid_argument);
}

TEST(StepMetrics, FirstSampleAlreadyPastTheLevelIsTheCrossing) {
  // Window from the first sample of the series with an explicit y0: the 10 % and 90 % levels
  // are both reached at t[0] (the crossing is never later than a sample past the level).
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3};
  const std::vector<double> y = {0.95, 1.0, 1.0, 1.0};
  StepWindow w;
  w.t_end = 0.3;
  w.target = 1.0;
  w.initial = 0.0;
  const StepMetrics m = computeStepMetrics(t, y, w);
  EXPECT_EQ(m.rise_time, 0.0);
}
