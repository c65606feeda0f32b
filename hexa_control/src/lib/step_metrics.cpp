#include "hexa_control/step_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hexa_control {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void checkSeries(const std::vector<double>& t, const std::vector<double>& y) {
  if (t.size() != y.size() || t.size() < 2)
    throw std::invalid_argument("step metrics: t and y must have the same size (>= 2)");
}

// Value at or just before time `at` (first sample if `at` precedes the series).
double valueAt(const std::vector<double>& t, const std::vector<double>& y, double at) {
  auto it = std::upper_bound(t.begin(), t.end(), at);
  if (it == t.begin()) return y.front();
  return y[static_cast<size_t>(std::distance(t.begin(), it)) - 1];
}

// First time in [t0, t1] at which s(y - y0) >= level, linearly interpolated. NaN if never.
// The first sample of the window is taken as is, also when it is the first of the series (the
// loop used to start at k = 1 and then reported the second sample: analyze's definition).
double firstCrossing(const std::vector<double>& t, const std::vector<double>& y, double t0,
                     double t1, double y0, double s, double level) {
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t0) continue;
    if (t[k] > t1) break;
    const double b = s * (y[k] - y0);
    if (b >= level) {
      if (k == 0 || t[k - 1] < t0) return t[k];
      const double a = s * (y[k - 1] - y0);
      if (a >= level || b == a) return t[k];
      return t[k - 1] + (level - a) / (b - a) * (t[k] - t[k - 1]);
    }
  }
  return kNaN;
}

}  // namespace

StepMetrics computeStepMetrics(const std::vector<double>& t, const std::vector<double>& y,
                               const StepWindow& w) {
  checkSeries(t, y);
  StepMetrics m;
  m.initial = std::isfinite(w.initial) ? w.initial : valueAt(t, y, w.t_step);
  m.target = w.target;
  const double amplitude = w.target - m.initial;
  if (amplitude == 0.0) throw std::invalid_argument("step metrics: zero step amplitude");
  const double s = amplitude > 0.0 ? 1.0 : -1.0;
  const double a = std::abs(amplitude);

  const double t10 = firstCrossing(t, y, w.t_step, w.t_end, m.initial, s, 0.1 * a);
  const double t90 = firstCrossing(t, y, w.t_step, w.t_end, m.initial, s, 0.9 * a);
  m.rise_time = t90 - t10;  // NaN propagates

  double peak = 0.0, last_outside = -1.0, sum = 0.0, max_abs = 0.0;
  int count = 0;
  bool outside_at_end = false;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < w.t_step || t[k] > w.t_end) continue;
    peak = std::max(peak, s * (y[k] - w.target));
    outside_at_end = std::abs(y[k] - w.target) > w.settling_band * a;
    if (outside_at_end) last_outside = t[k];
    if (t[k] >= w.t_end - w.ss_window) {
      sum += w.target - y[k];
      max_abs = std::max(max_abs, std::abs(w.target - y[k]));
      ++count;
    }
  }
  m.overshoot_percent = 100.0 * peak / a;
  m.settling_time = outside_at_end ? kNaN : (last_outside < 0.0 ? 0.0 : last_outside - w.t_step);
  if (count > 0) {
    m.steady_state_error = sum / count;
    m.steady_state_error_percent = 100.0 * std::abs(m.steady_state_error) / a;
    m.steady_state_max_abs_error = max_abs;
  }
  return m;
}

CouplingMetrics computeCoupling(const std::vector<double>& t, const std::vector<double>& y,
                                double t_step, double t_end, double y_ref, double recovery_band) {
  checkSeries(t, y);
  CouplingMetrics c;
  double peak = 0.0, last_outside = -1.0;
  bool outside_at_end = false;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t_step || t[k] > t_end) continue;
    const double d = std::abs(y[k] - y_ref);
    peak = std::max(peak, d);
    outside_at_end = d > recovery_band;
    if (outside_at_end) last_outside = t[k];
  }
  c.peak = peak;
  c.recovery_time = outside_at_end ? kNaN : (last_outside < 0.0 ? 0.0 : last_outside - t_step);
  return c;
}

double maxDeviation(const std::vector<double>& t, const std::vector<double>& y, double t0,
                    double t1, double y_ref) {
  checkSeries(t, y);
  double d = 0.0;
  for (size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t0 && t[k] <= t1) d = std::max(d, std::abs(y[k] - y_ref));
  return d;
}

}  // namespace hexa_control
