"""The step metrics as analyze computed them in Python before the binding (commit 76695ad,
scripts/analyze), kept verbatim as the reference that test/test_metrics.py and the hexa_test
Fig. 10 system test hold the C++ implementation (metrics.py) to: same values to 1e-12 on
synthetic responses and on recorded bags. Not used by the tools.
"""
import math

import numpy as np


def _first_crossing(t, s_dev, level, i0):
    """First time at index >= i0 where s_dev reaches level, interpolated with the sample before."""
    idx = np.nonzero(s_dev[i0:] >= level)[0]
    if idx.size == 0:
        return math.nan
    j = i0 + int(idx[0])
    if j == i0:
        return float(t[j])
    d = s_dev[j] - s_dev[j - 1]
    frac = (level - s_dev[j - 1]) / d if d != 0 else 1.0
    return float(t[j - 1] + frac * (t[j] - t[j - 1]))


def step_metrics(t, y, t_step, t_end, target, settling_band=0.02, ss_window=0.1, initial=None):
    """Step response metrics of y(t) for a step to `target` commanded at t_step.

    y0 = `initial` or the sample at or just before t_step; A = target - y0, s = sign(A).
    rise_time: t90 - t10, first times after t_step where s (y - y0) reaches 0.1|A| / 0.9|A|
      (linear interpolation), NaN if not reached before t_end.
    overshoot_percent: 100 max(0, max s (y - y1)) / |A| over [t_step, t_end].
    settling_time: last time in [t_step, t_end] with |y - y1| > band |A|, from t_step (0 if
      always inside, NaN if still outside at t_end).
    steady_state_error: mean (y1 - y) over [t_end - ss_window, t_end]; also |.| in % of |A| and
      the max |y1 - y| over that window.
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    nan = math.nan
    out = dict(initial=nan, target=float(target), rise_time=nan, overshoot_percent=nan,
               settling_time=nan, steady_state_error=nan, steady_state_error_percent=nan,
               steady_state_max_abs_error=nan)
    before = np.nonzero(t <= t_step)[0]
    y0 = float(initial) if initial is not None else (float(y[before[-1]]) if before.size else nan)
    out["initial"] = y0
    amp = target - y0
    win = (t >= t_step) & (t <= t_end)
    if not np.isfinite(amp) or amp == 0.0 or not win.any():
        return out
    s = 1.0 if amp > 0 else -1.0
    a = abs(amp)
    i0 = int(np.nonzero(win)[0][0])
    i1 = int(np.nonzero(win)[0][-1])
    tw, yw = t[: i1 + 1], y[: i1 + 1]
    s_dev = s * (yw - y0)
    t10 = _first_crossing(tw, s_dev, 0.1 * a, i0)
    t90 = _first_crossing(tw, s_dev, 0.9 * a, i0)
    if np.isfinite(t10) and np.isfinite(t90):
        out["rise_time"] = t90 - t10
    out["overshoot_percent"] = 100.0 * max(0.0, float(np.max(s * (y[win] - target)))) / a
    tin, yin = t[win], y[win]
    outside = np.abs(yin - target) > settling_band * a
    if outside[-1]:
        out["settling_time"] = nan
    elif not outside.any():
        out["settling_time"] = 0.0
    else:
        j = int(np.nonzero(outside)[0][-1])
        out["settling_time"] = float(tin[j] - t_step)
    ss = win & (t >= t_end - ss_window)
    if ss.any():
        err = target - y[ss]
        out["steady_state_error"] = float(np.mean(err))
        out["steady_state_error_percent"] = 100.0 * abs(out["steady_state_error"]) / a
        out["steady_state_max_abs_error"] = float(np.max(np.abs(err)))
    return out


def coupling(t, y, t_step, t_end, y_ref, recovery_band):
    """Peak |y - y_ref| over [t_step, t_end] and the recovery time: last time |y - y_ref| >
    recovery_band, from t_step (0 if never, NaN if still outside at t_end)."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    win = (t >= t_step) & (t <= t_end)
    if not win.any():
        return math.nan, math.nan
    dev = np.abs(y[win] - y_ref)
    out = np.nonzero(dev > recovery_band)[0]
    if dev[-1] > recovery_band:
        recovery = math.nan
    else:
        recovery = 0.0 if out.size == 0 else float(t[win][out[-1]] - t_step)
    return float(np.max(dev)), recovery




def compare_step_tables(run, **options):
    """analyze.step_table(run) computed with the C++ metrics (hexa_bringup.metrics) and with this
    reference: (max |difference| over every numeric field of every row, number of values
    compared, fields where only one of the two is NaN or the rows differ otherwise)."""
    from hexa_bringup import analyze
    _, rows = analyze.step_table(run, **options)
    saved = analyze.step_metrics, analyze.coupling
    analyze.step_metrics, analyze.coupling = step_metrics, coupling
    try:
        _, ref_rows = analyze.step_table(run, **options)
    finally:
        analyze.step_metrics, analyze.coupling = saved
    worst, count, mismatched = 0.0, 0, []
    if len(rows) != len(ref_rows):
        return math.inf, 0, ["%d rows vs %d" % (len(rows), len(ref_rows))]
    for k, (a, b) in enumerate(zip(rows, ref_rows)):
        for key in sorted(set(a) | set(b)):
            va, vb = a.get(key), b.get(key)
            pairs = zip(va, vb) if isinstance(va, list) else [(va, vb)]
            for x, y in pairs:
                if isinstance(x, str) or isinstance(y, str):
                    if x != y:
                        mismatched.append("row %d %s: %r vs %r" % (k, key, x, y))
                    continue
                if math.isnan(x) or math.isnan(y):
                    if not (math.isnan(x) and math.isnan(y)):
                        mismatched.append("row %d %s: %r vs %r" % (k, key, x, y))
                    continue
                worst = max(worst, abs(x - y))
                count += 1
    return worst, count, mismatched
