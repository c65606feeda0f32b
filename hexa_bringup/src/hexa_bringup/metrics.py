"""Step-response metrics of the tools: the C++ definitions of hexa_control/step_metrics.h
(computeStepMetrics, computeCoupling) called through the pybind11 module _native, so that the
tools, the closed-loop gtests and fig10_library share one implementation.

The wrappers add only the tools' conventions for "nothing to measure", where the C++ functions
throw or report zeros: no sample at or before the step (and no `initial`), a zero or non-finite
step, an empty window -> every metric NaN; a NaN sample or reference in the window -> the peak
metrics NaN (the C++ maxima skip NaN samples). These are the values analyze printed before the
binding (metrics_reference.py, checked by test/test_metrics.py), except that a window holding a
NaN sample used to report overshoot 0 (Python's max(0, nan)); it is NaN now.
"""
import math

import numpy as np

from hexa_bringup import _native

NAN = math.nan


def _nan_metrics(target, initial):
    return dict(initial=initial, target=float(target), rise_time=NAN, overshoot_percent=NAN,
                settling_time=NAN, steady_state_error=NAN, steady_state_error_percent=NAN,
                steady_state_max_abs_error=NAN)


def step_metrics(t, y, t_step, t_end, target, settling_band=0.02, ss_window=0.1, initial=None):
    """Step response metrics of y(t) for a step to `target` commanded at t_step, evaluated over
    [t_step, t_end] (definitions: hexa_control/step_metrics.h, README "Analysis").

    y0 = `initial` or the sample at or just before t_step. Returns a dict with initial, target,
    rise_time (10-90 %), overshoot_percent, settling_time (band = settling_band of the step),
    steady_state_error (mean of target - y over the last ss_window s), its percentage of the
    step and steady_state_max_abs_error.
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    before = np.nonzero(t <= t_step)[0]
    y0 = float(initial) if initial is not None else (float(y[before[-1]]) if before.size else NAN)
    amp = target - y0
    win = (t >= t_step) & (t <= t_end)
    if not np.isfinite(amp) or amp == 0.0 or not win.any():
        return _nan_metrics(target, y0)
    out = _native.step_metrics(t, y, float(t_step), float(t_end), float(target),
                               float(settling_band), float(ss_window), y0)
    if np.isnan(y[win]).any():
        out["overshoot_percent"] = NAN
        if np.isnan(y[win & (t >= t_end - ss_window)]).any():
            out["steady_state_max_abs_error"] = NAN
    return out


def coupling(t, y, t_step, t_end, y_ref, recovery_band):
    """(peak, recovery): peak |y - y_ref| over [t_step, t_end] and the recovery time, the last
    time |y - y_ref| > recovery_band after t_step (0 if never, NaN if still outside at t_end)."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    win = (t >= t_step) & (t <= t_end)
    if not win.any():
        return NAN, NAN
    peak, recovery = _native.coupling(t, y, float(t_step), float(t_end), float(y_ref),
                                      float(recovery_band))
    if not math.isfinite(y_ref) or np.isnan(y[win]).any():
        peak = NAN
    return peak, recovery


def rms_error(t, y, t_step, t_end, target):
    """RMS of target - y over [t_step, t_end] (analyze's table only; no C++ counterpart)."""
    win = (np.asarray(t) >= t_step) & (np.asarray(t) <= t_end)
    if not win.any():
        return NAN
    e = target - np.asarray(y)[win]
    return float(math.sqrt(np.mean(e * e)))
