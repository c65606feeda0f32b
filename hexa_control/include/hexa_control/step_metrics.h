// Step-response metrics shared by the closed-loop tests, the comparison tool and (by definition,
// README.md "Metric definitions") the bringup analysis script. Pure C++17.
//
// A response is a uniformly or non-uniformly sampled signal y(t) (t strictly increasing). For a
// step from y0 to y1 = y0 + A commanded at t_step (A != 0, direction s = sign(A)):
//   - y0 (initial value): `initial` if given, else the sample at or just before t_step.
//   - rise time (10-90 %): t90 - t10, where t10 / t90 are the first times after t_step at which
//     s (y - y0) reaches 0.1 |A| / 0.9 |A|, linearly interpolated between samples. NaN if not
//     reached before t_end.
//   - overshoot (%): 100 * max(0, max over [t_step, t_end] of s (y - y1)) / |A|.
//   - settling time (band %): the last time in [t_step, t_end] at which |y - y1| > band |A|,
//     measured from t_step (0 if always inside; NaN if still outside at t_end).
//   - steady-state error: mean of (y1 - y) over the window [t_end - ss_window, t_end]
//     (absolute, signal units) and in % of |A|; the max |y1 - y| over the window is also given.
// Coupling peak: for a signal that should stay at its value y_ref while ANOTHER axis steps,
//   peak = max |y - y_ref| over [t_step, t_end], in signal units (callers divide by the other
//   axis's command), and the recovery time = last time |y - y_ref| > recovery_band, from t_step.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

namespace hexa_control {

struct StepMetrics {
  double initial = std::numeric_limits<double>::quiet_NaN();    // y0
  double target = std::numeric_limits<double>::quiet_NaN();     // y1
  double rise_time = std::numeric_limits<double>::quiet_NaN();  // s, 10-90 %
  double overshoot_percent = std::numeric_limits<double>::quiet_NaN();
  double settling_time = std::numeric_limits<double>::quiet_NaN();  // s after t_step
  double steady_state_error =
      std::numeric_limits<double>::quiet_NaN();  // signal units, y1 - mean(y)
  double steady_state_error_percent = std::numeric_limits<double>::quiet_NaN();  // of |A|
  double steady_state_max_abs_error = std::numeric_limits<double>::quiet_NaN();  // signal units
};

struct StepWindow {
  double t_step = 0.0;          // s, time of the step command
  double t_end = 0.0;           // s, end of the evaluation window (exclusive of later steps)
  double target = 0.0;          // y1, the commanded value after the step
  double settling_band = 0.02;  // fraction of |A|
  double ss_window = 0.1;       // s, averaging window for the steady-state error, ending at t_end
  // y0: NaN = take the sample at or just before t_step.
  double initial = std::numeric_limits<double>::quiet_NaN();
};

StepMetrics computeStepMetrics(const std::vector<double>& t, const std::vector<double>& y,
                               const StepWindow& w);

struct CouplingMetrics {
  double peak = std::numeric_limits<double>::quiet_NaN();           // signal units, max |y - y_ref|
  double recovery_time = std::numeric_limits<double>::quiet_NaN();  // s after t_step
};

CouplingMetrics computeCoupling(const std::vector<double>& t, const std::vector<double>& y,
                                double t_step, double t_end, double y_ref, double recovery_band);

// Max |y - y_ref| over [t0, t1].
double maxDeviation(const std::vector<double>& t, const std::vector<double>& y, double t0,
                    double t1, double y_ref);

}  // namespace hexa_control
