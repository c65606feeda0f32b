// Closed loop at library level (hexa_sim/closed_loop.h on the vehicle loop): MultirotorPlant (Table
// 1, hexa_x_paper.yaml) + sequential-desaturation allocation + rotor-speed bypass with the
// documented motor time constant T_m = 0.02 s + the DI controllers, 1 kHz. Asserts the issue's
// bounds for DI with adaptation; DI without adaptation and the PID baseline are printed (and
// sanity-checked).
#include <cstdio>

#include <gtest/gtest.h>

#include "hexa_sim/closed_loop.h"

using namespace hexa_control;
using namespace hexa_sim::closed_loop;

namespace {

std::vector<Metric> fly(const Scenario& sc, ControllerKind kind,
                        std::vector<Metric> (*metrics)(const Scenario&, const Trace&)) {
  LoopOptions o;
  o.controller = kind;
  const Trace tr = runScenario(paperVehicle(), sc, o);
  const std::vector<Metric> m = metrics(sc, tr);
  for (const auto& x : m)
    std::printf("%-14s %-11s %-30s %10.4f %-4s (bound %g)\n", sc.name.c_str(), label(kind).c_str(),
                x.name.c_str(), x.value, x.unit.c_str(), x.bound);
  return m;
}

void expectAllBounds(const std::vector<Metric>& m, const std::string& scenario) {
  int bounded = 0;
  for (const auto& x : m) {
    if (!std::isfinite(x.bound)) continue;
    ++bounded;
    EXPECT_TRUE(x.pass()) << scenario << ": " << x.name << " = " << x.value << " " << x.unit
                          << " > " << x.bound;
  }
  EXPECT_GT(bounded, 0);
}

std::vector<Metric> distDi(const Scenario& s, const Trace& t) {
  return disturbanceMetrics(s, t, 1.0);
}
std::vector<Metric> distReport(const Scenario& s, const Trace& t) {
  return disturbanceMetrics(s, t, std::numeric_limits<double>::quiet_NaN());
}

}  // namespace

TEST(ClosedLoop, Fig8RateStepsOfOneDegreePerSecond) {
  expectAllBounds(fly(fig8(), ControllerKind::kDi, fig8Metrics), "fig8");
}

TEST(ClosedLoop, Fig9RateStepsOfThirtyDegreesPerSecond) {
  expectAllBounds(fly(fig9(), ControllerKind::kDi, fig9Metrics), "fig9");
}

TEST(ClosedLoop, Fig10AttitudeAndAltitudeSteps) {
  expectAllBounds(fly(fig10(), ControllerKind::kDi, fig10Metrics), "fig10");
}

TEST(ClosedLoop, Fig9WithPlantInertiaPlusMinus30Percent) {
  expectAllBounds(fly(fig9Inertia("fig9 I+30%", 1.3), ControllerKind::kDi, fig9Metrics),
                  "fig9 I+30%");
  expectAllBounds(fly(fig9Inertia("fig9 I-30%", 0.7), ControllerKind::kDi, fig9Metrics),
                  "fig9 I-30%");
}

TEST(ClosedLoop, TorqueDisturbanceStepsWithAdaptationRecoverWithinOneSecond) {
  for (double scale : {1.0, 1.3, 0.7}) {
    const Scenario sc = disturbance("dist I x" + std::to_string(scale).substr(0, 3), scale);
    expectAllBounds(fly(sc, ControllerKind::kDi, distDi), sc.name);
  }
}

TEST(ClosedLoop, WithoutAdaptationTheDisturbanceLeavesAMeasuredResidual) {
  // Reported, not a performance bound: the residual must exist (the PD loop has no integral
  // action) and be finite; its value is printed for the README/comparison table.
  const Scenario sc = disturbance("dist I x1.0", 1.0);
  const std::vector<Metric> m = fly(sc, ControllerKind::kDiNoAdaptation, distReport);
  for (const char* axis : {"phi", "theta", "psi"}) {
    const double residual = find(m, std::string(axis) + " dist. residual error").value;
    EXPECT_TRUE(std::isfinite(residual)) << axis;
    EXPECT_GT(residual, 0.05) << axis;  // > 1 % of the 5 deg command: adaptation is what removes it
    EXPECT_LT(residual, 5.0) << axis;   // sanity: still flying
  }
  fly(sc, ControllerKind::kPid, distReport);
}

TEST(ClosedLoop, RunsAreDeterministic) {
  LoopOptions o;
  const Trace a = runScenario(paperVehicle(), fig8(), o);
  const Trace b = runScenario(paperVehicle(), fig8(), o);
  ASSERT_EQ(a.t.size(), b.t.size());
  for (size_t k = 0; k < a.t.size(); ++k) ASSERT_EQ(a.rate[k], b.rate[k]) << k;
}
