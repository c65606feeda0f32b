"""campaign report: success-rate tables and heatmaps of a campaign's results (Markdown + PNG),
and the sim.launch arguments that fly any case through the ROS graph.

  campaign report RESULTS_DIR [--out DIR] [--heatmap A,B ...]
  campaign report RESULTS_DIR --case ID      # writes the case's files, prints roslaunch ...
"""
import argparse
import collections
import itertools
import json
import math
import os
import sys

from hexa_bringup import campaign

# Parameters shown as axes, in this order of preference (the first two vary -> first heatmap).
AXIS_ORDER = ["mass_scale", "inertia_scale", "motor_time_constant_scale",
              "thrust_coefficient_scale", "torque_coefficient_scale", "fault_rotor", "fault_time",
              "fault_efficiency", "initial_roll_deg", "initial_pitch_deg", "initial_p_deg_s",
              "initial_q_deg_s", "initial_r_deg_s"]
SCALES = [p for p in AXIS_ORDER if p.endswith("_scale")]
MAX_LEVELS = 8  # a parameter with more distinct values (drawn ones) is binned


def load_rows(path):
    """The rows of a results directory (results.json; results.jsonl if the run was stopped)."""
    if os.path.isdir(path):
        if os.path.exists(os.path.join(path, "results.json")):
            path = os.path.join(path, "results.json")
        else:
            path = os.path.join(path, "results.jsonl")
    if path.endswith(".jsonl"):
        with open(path) as f:
            return [json.loads(line) for line in f if line.endswith("\n")]
    with open(path) as f:
        return json.load(f)


def _rate(rows):
    n = len(rows)
    return (100.0 * sum(1 for r in rows if r.get("success")) / n) if n else math.nan


def _levels(rows, name):
    """(level label per row, ordered labels): the values, or bins when there are many."""
    values = [r[name] for r in rows]
    distinct = sorted(set(values))
    if len(distinct) <= MAX_LEVELS:
        labels = ["%g" % v for v in values]
        return labels, ["%g" % v for v in distinct]
    lo, hi = distinct[0], distinct[-1]
    width = (hi - lo) / MAX_LEVELS
    edges = [lo + i * width for i in range(MAX_LEVELS + 1)]
    names = ["%.3g-%.3g" % (edges[i], edges[i + 1]) for i in range(MAX_LEVELS)]
    labels = [names[min(MAX_LEVELS - 1, int((v - lo) / width))] for v in values]
    return labels, names


def varying(rows):
    return [p for p in AXIS_ORDER if len({r.get(p) for r in rows}) > 1]


def _table(header, lines):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(x) for x in line) + " |" for line in lines]
    return "\n".join(out)


def _fmt(rate):
    return "–" if math.isnan(rate) else "%.0f %%" % rate


def controllers_of(rows):
    seen = []
    for r in rows:
        if r["controller"] not in seen:
            seen.append(r["controller"])
    return seen


def fault_label(r):
    return "none" if not r["fault_rotor"] else "rotor %d (eff. %g) at %g s" % (
        r["fault_rotor"], r["fault_efficiency"], r["fault_time"])


def envelope(rows, scales):
    """Largest d (from the levels in the data) such that every case with |scale - 1| <= d for
    every scale in `scales` is successful; None when even the nominal cases fail."""
    deviations = sorted({round(abs(r[s] - 1.0), 9) for r in rows for s in scales})
    best = None
    for d in deviations:
        inside = [r for r in rows if all(abs(r[s] - 1.0) <= d + 1e-9 for s in scales)]
        if inside and all(r.get("success") for r in inside):
            best = d
        else:
            break
    return best


def heatmap(rows, a, b, controllers, path, title="", metric=None):
    """Success % (or, with `metric`, the median of that column) of the cases in each cell of
    a x b, one panel per controller."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    la, na = _levels(rows, a)
    lb, nb = _levels(rows, b)
    fig, axes = plt.subplots(1, len(controllers), figsize=(3.2 * len(controllers) + 0.8, 3.4),
                             squeeze=False)
    grids = []
    for ctrl in controllers:
        grid = [[math.nan] * len(na) for _ in nb]
        cells = collections.defaultdict(list)
        for r, xa, xb in zip(rows, la, lb):
            if r["controller"] == ctrl:
                cells[xa, xb].append(r)
        for (xa, xb), rs in cells.items():
            if metric is None:
                value = _rate(rs)
            else:
                value = _median([r[metric] for r in rs if r["status"] == "ok"
                                 and math.isfinite(r.get(metric, math.nan))])
            grid[nb.index(xb)][na.index(xa)] = value
        grids.append(grid)
    if metric is None:
        low, high, cmap, fmt, label = 0, 100, "RdYlGn", "%.0f", "success %"
    else:  # one colour scale for every controller, so that the panels compare
        finite = [v for g in grids for line in g for v in line if math.isfinite(v)]
        low, high = (min(finite), max(finite)) if finite else (0, 1)
        cmap, fmt, label = "viridis_r", "%.2g", "median " + metric
    image = None
    for ax, ctrl, grid in zip(axes[0], controllers, grids):
        image = ax.imshow(grid, origin="lower", vmin=low, vmax=high, cmap=cmap, aspect="auto")
        for i in range(len(nb)):
            for j in range(len(na)):
                if not math.isnan(grid[i][j]):
                    ax.text(j, i, fmt % grid[i][j], ha="center", va="center", fontsize=6)
        ax.set_xticks(range(len(na)))
        ax.set_xticklabels(na, rotation=45, fontsize=7)
        ax.set_yticks(range(len(nb)))
        ax.set_yticklabels(nb, fontsize=7)
        ax.set_xlabel(a, fontsize=8)
        ax.set_title(ctrl, fontsize=9)
    axes[0][0].set_ylabel(b, fontsize=8)
    fig.colorbar(image, ax=list(axes[0]), label=label, shrink=0.8)
    if title:
        fig.suptitle(title, fontsize=9)
    fig.savefig(path, dpi=80, bbox_inches="tight")
    plt.close(fig)


CRITERIA = [("attitude (roll, pitch)", ("final roll", "final pitch")), ("yaw", ("final yaw",)),
            ("altitude", ("final z",)), ("position (x, y)", ("final x", "final y")),
            ("rates", ("final p", "final q", "final r")), ("tilt", ("tilt",)),
            ("ground contact", ("ground contact",)), ("finite state", ("state not finite",))]


def criteria_section(rows, controllers, lines):
    """Per success criterion, the share of the cases that meet it: which bound makes the
    success rate."""
    ok = [r for r in rows if r["status"] == "ok"]
    if not ok:
        return
    lines.append("\n### Cases meeting each criterion\n")
    table = []
    for name, prefixes in CRITERIA:
        applies = any(any(("final_" + p.split(" ")[1]) in r for r in ok)
                      for p in prefixes if p.startswith("final"))
        if not applies and prefixes[0].startswith("final"):
            continue
        line = [name]
        for c in controllers:
            rs = [r for r in ok if r["controller"] == c]
            met = sum(1 for r in rs if not any(part.startswith(prefixes)
                                               for part in (r.get("reason") or "").split("; ")))
            line.append(_fmt(100.0 * met / len(rs)) if rs else "–")
        table.append(line)
    lines.append(_table(["criterion"] + controllers, table))


AXIS_UNITS = {"roll": "deg", "pitch": "deg", "yaw": "deg", "p": "deg/s", "q": "deg/s",
              "r": "deg/s", "x": "m", "y": "m", "z": "m"}


def _median(values):
    v = sorted(values)
    return v[len(v) // 2] if v else math.nan


def errors_section(rows, controllers, lines):
    """Final errors per axis (median and worst case per controller), whatever the bounds: how
    close to their bounds the controllers come."""
    ok = [r for r in rows if r["status"] == "ok"]
    axes = [a for a in AXIS_UNITS if any("final_" + a in r for r in ok)]
    if not axes:
        return
    lines.append("\n### Final errors (mean |error| over the final window): median / worst case\n")
    table = []
    for axis in axes:
        line = ["%s (%s)" % (axis, AXIS_UNITS[axis])]
        for c in controllers:
            v = [r["final_" + axis] for r in ok if r["controller"] == c
                 and math.isfinite(r.get("final_" + axis, math.nan))]
            line.append("%.3g / %.3g" % (_median(v), max(v)) if v else "–")
        table.append(line)
    v = {c: [r["max_tilt_deg"] for r in ok if r["controller"] == c] for c in controllers}
    table.append(["max tilt (deg)"] + ["%.3g / %.3g" % (_median(v[c]), max(v[c])) if v[c]
                                       else "–" for c in controllers])
    lines.append(_table(["axis"] + controllers, table))


def adaptation(rows):
    """di against di_noadapt on the same plant and scenario: where the adaptive vector helps or
    hurts (success, and the final roll/pitch error)."""
    key = ("scenario", "mode", "airframe", "grid_point", "sample", "seed")
    on = {tuple(r[k] for k in key): r for r in rows if r["controller"] == "di"}
    off = {tuple(r[k] for k in key): r for r in rows if r["controller"] == "di_noadapt"}
    pairs = [(on[k], off[k]) for k in on if k in off]
    return pairs


def adaptation_section(rows, out_lines):
    pairs = adaptation(rows)
    if not pairs:
        return
    out_lines.append("\n## The adaptive vector: di against di_noadapt\n")
    out_lines.append("Pairs of cases with the same plant, fault and scenario (%d pairs). "
                     "*helps*: only `di` succeeds; *hurts*: only `di_noadapt` succeeds.\n"
                     % len(pairs))
    groups = collections.defaultdict(list)
    for a, b in pairs:
        groups[fault_label(a)].append((a, b))
    lines = []
    for label in sorted(groups):
        ps = groups[label]
        helps = sum(1 for a, b in ps if a["success"] and not b["success"])
        hurts = sum(1 for a, b in ps if b["success"] and not a["success"])
        lines.append([label, len(ps), "%.0f %%" % (100.0 * sum(a["success"] for a, _ in ps)
                                                   / len(ps)),
                      "%.0f %%" % (100.0 * sum(b["success"] for _, b in ps) / len(ps)),
                      helps, hurts])
    out_lines.append(_table(["fault", "pairs", "di success", "di_noadapt success", "helps",
                             "hurts"], lines))
    axes = [a for a in ("roll", "pitch", "yaw", "z", "p", "q", "r", "x", "y")
            if any("final_" + a in p[0] for p in pairs)]
    lines = []
    for label in sorted(groups):
        for axis in axes:
            k = "final_" + axis
            both = [(a[k], b[k]) for a, b in groups[label] if a["status"] == b["status"] == "ok"
                    and math.isfinite(a.get(k, math.nan)) and math.isfinite(b.get(k, math.nan))]
            if not both:
                continue
            on, off = [x for x, _ in both], [y for _, y in both]
            better = sum(1 for x, y in both if x < y)
            worse = sum(1 for x, y in both if x > y)
            lines.append([label, "%s (%s)" % (axis, AXIS_UNITS[axis]),
                          "%.3g / %.3g" % (_median(on), max(on)),
                          "%.3g / %.3g" % (_median(off), max(off)), better, worse])
    out_lines.append("\nFinal error (mean |error| over the final window), median / worst case, "
                     "over the pairs both flew without an error; *smaller*, *larger*: pairs where "
                     "`di`'s error is smaller / larger than `di_noadapt`'s:\n")
    out_lines.append(_table(["fault", "axis", "di", "di_noadapt", "smaller", "larger"], lines))


def rerun_command(row, directory):
    args = campaign.write_case_files(row, directory)
    return "roslaunch hexa_bringup sim.launch " + " ".join(args)


def report(rows, directory, heatmaps=None, results_dir=None, metrics=()):
    """Writes report.md and the PNGs into `directory`; returns the Markdown text."""
    os.makedirs(directory, exist_ok=True)
    controllers = controllers_of(rows)
    lines = ["# Campaign report\n"]
    errors = [r for r in rows if r["status"] != "ok"]
    lines.append("%d cases, %d successful (%.1f %%), %d failed with an error. Success: "
                 "hexa_bringup/README.md \"Campaigns\".\n" % (
                     len(rows), sum(1 for r in rows if r.get("success")), _rate(rows),
                     len(errors)))
    lines.append("## Success rate per controller\n")
    by_ctrl = {c: [r for r in rows if r["controller"] == c] for c in controllers}
    scales = [s for s in SCALES if s in varying(rows)]
    head = ["controller", "cases", "successful", "rate", "errors"]
    if scales:
        head.append("every case successful within ± (%s)" % ", ".join(scales))
    table = []
    for c in controllers:
        rs = by_ctrl[c]
        line = [c, len(rs), sum(1 for r in rs if r.get("success")), _fmt(_rate(rs)),
                sum(1 for r in rs if r["status"] != "ok")]
        if scales:
            nominal_faults = collections.defaultdict(list)
            for r in rs:
                nominal_faults[fault_label(r)].append(r)
            parts = []
            for label in sorted(nominal_faults):
                d = envelope(nominal_faults[label], scales)
                parts.append("fault %s: %s" % (label, "not even the nominal plant" if d is None
                                               else "±%.0f %%" % (100 * d)))
            line.append("; ".join(parts))
        table.append(line)
    lines.append(_table(head, table))

    criteria_section(rows, controllers, lines)
    errors_section(rows, controllers, lines)

    groups = ["scenario", "fault"]
    lines.append("\n## Per scenario and fault\n")
    cells = collections.defaultdict(list)
    for r in rows:
        cells[r["scenario"], fault_label(r), r["controller"]].append(r)
    keys = sorted({(s, f) for s, f, _ in cells})
    lines.append(_table(groups + controllers,
                        [[s, f] + [_fmt(_rate(cells.get((s, f, c), []))) for c in controllers]
                         for s, f in keys]))

    vary = varying(rows)
    for p in vary:
        labels, names = _levels(rows, p)
        lines.append("\n### Success rate against %s\n" % p)
        per = collections.defaultdict(list)
        for r, lab in zip(rows, labels):
            per[lab, r["controller"]].append(r)
        lines.append(_table([p] + controllers, [[n] + [_fmt(_rate(per.get((n, c), [])))
                                                       for c in controllers] for n in names]))

    # Faults are not heatmap axes: every heatmap is drawn per fault instead.
    pairs = heatmaps or [tuple(x) for x in itertools.combinations(
        [p for p in vary if not p.startswith("fault_")], 2)][:6]
    if pairs:
        lines.append("\n## Heatmaps (success %, every other input pooled)\n")
    for a, b in pairs:
        for label, subset in _fault_subsets(rows):
            name = "heatmap_%s_%s%s.png" % (a, b, label["suffix"])
            heatmap(subset, a, b, controllers, os.path.join(directory, name),
                    "success %% (%d cases), fault: %s" % (len(subset), label["text"]))
            lines.append("%s × %s, fault: %s\n\n![%s](%s)\n" % (a, b, label["text"], name, name))

    if metrics and pairs:
        a, b = pairs[0]
        lines.append("\n## Heatmaps of final errors (median per cell)\n")
        for metric in metrics:
            for label, subset in _fault_subsets(rows):
                name = "median_%s_%s_%s%s.png" % (metric, a, b, label["suffix"])
                heatmap(subset, a, b, controllers, os.path.join(directory, name),
                        "median %s, fault: %s" % (metric, label["text"]), metric)
                lines.append("%s over %s × %s, fault: %s\n\n![%s](%s)\n" % (
                    metric, a, b, label["text"], name, name))

    adaptation_section(rows, lines)

    reasons = collections.Counter()
    for r in rows:
        if not r.get("success"):
            for part in (r.get("reason") or "").split("; "):
                reasons[r["controller"], part.split(" ")[0] + " " + part.split(" ")[1]
                        if part.startswith("final") else part.split(" at ")[0]] += 1
    if reasons:
        lines.append("\n## Why cases fail (criteria missed; a case can miss several)\n")
        lines.append(_table(["controller", "criterion", "cases"],
                            [[c, k, n] for (c, k), n in sorted(reasons.items())]))
    if errors:
        lines.append("\n## Cases that raised an error\n")
        lines.append(_table(["id", "controller", "error"],
                            [[r["id"], r["controller"], r.get("error", "")] for r in errors[:20]]))

    if results_dir is not None:
        lines.append("\n## Re-running a case through the ROS graph\n")
        lines.append("`campaign report %s --case ID` writes the case's plant airframe and "
                     "scenario (and settings) into `cases/ID/` and prints the command; the "
                     "graph's run is bit-identical to the loop's (hexa_test "
                     "`campaign_rerun.test`). The first unsuccessful case of each controller (its "
                     "first case when every one succeeded):\n" % results_dir)
        for c in controllers:
            bad = [r for r in by_ctrl[c] if not r.get("success")]
            r = bad[0] if bad else by_ctrl[c][0]
            why = (r.get("reason") or r.get("error")) if bad else "successful, as every case"
            cmd = rerun_command(r, os.path.join(results_dir, "cases", r["id"]))
            lines.append("- `%s` %s (%s):\n\n  ```\n  %s\n  ```\n" % (
                c, r["id"], why, cmd.replace(os.path.abspath(results_dir), "RESULTS")))
    text = "\n".join(lines) + "\n"
    with open(os.path.join(directory, "report.md"), "w") as f:
        f.write(text)
    return text


def _fault_subsets(rows):
    """All rows, and the rows per fault when faults vary (a fault dominates every heatmap)."""
    faults = sorted({fault_label(r) for r in rows})
    if len(faults) == 1:
        return [({"suffix": "", "text": faults[0]}, rows)]
    out = []
    for i, f in enumerate(faults):
        out.append(({"suffix": "_fault%d" % i, "text": f},
                    [r for r in rows if fault_label(r) == f]))
    return out


def main(argv=None):
    p = argparse.ArgumentParser(prog="campaign report", description="Report of a campaign's "
                                "results (success tables, heatmaps) as Markdown and PNG.")
    p.add_argument("results", help="results directory of `campaign` (or its results.json)")
    p.add_argument("--out", help="report directory (default: RESULTS/report)")
    p.add_argument("--heatmap", action="append", default=[], metavar="A,B",
                   help="parameter pair of a heatmap (repeatable; default: pairs that vary)")
    p.add_argument("--metric", action="append", default=[], metavar="COLUMN",
                   help="also draw heatmaps of the median of this column (e.g. final_roll) over "
                   "the first heatmap's pair (repeatable)")
    p.add_argument("--case", help="a case id: write its files into RESULTS/cases/ID and print "
                   "the roslaunch command that flies it through the ROS graph")
    a = p.parse_args(argv)
    rows = load_rows(a.results)
    results_dir = a.results if os.path.isdir(a.results) else os.path.dirname(a.results)
    if a.case:
        found = [r for r in rows if r["id"].startswith(a.case)]
        if len(found) != 1:
            print("campaign report: %d cases match id '%s'" % (len(found), a.case),
                  file=sys.stderr)
            return 2
        print(rerun_command(found[0], os.path.join(results_dir, "cases", found[0]["id"])))
        return 0
    pairs = [tuple(h.split(",")) for h in a.heatmap]
    out = a.out or os.path.join(results_dir, "report")
    known = set(rows[0]) if rows else set()
    for m in a.metric:
        if m not in known:
            print("campaign report: no column '%s' in the results" % m, file=sys.stderr)
            return 2
    report(rows, out, pairs or None, results_dir, a.metric)
    print("campaign report: %s" % os.path.join(out, "report.md"))
    return 0
