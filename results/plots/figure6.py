#!/usr/bin/python3
"""The layout of the paper's Figure 6 for one trial folder written by `fingerbench run`:
motor counts over time at the top, maximum pressure per finger over time in the middle, with each
finger's readjustment (dashed) and safety (dotted) thresholds and the decision events marked, and
below the object's displacement relative to the fingertips (from series.csv's tipF_*_m columns;
the panel says so when the series has none, as one read back from a database).

usage: figure6.py DIR [DIR...]   (reads DIR/series.csv and DIR/summary.json, writes DIR/figure.png;
                                  `fingerbench report` passes the folders of its chosen trials)
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

COLOURS = {"1": "tab:blue", "2": "tab:orange", "3": "tab:green"}
AXES = (("x", "tab:red"), ("y", "tab:purple"), ("z", "tab:brown"))


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def phases(rows, t):
    """(name, start, end) of each run of one phase, in order."""
    spans = []
    for r, ti in zip(rows, t):
        if not spans or spans[-1][0] != r["phase"]:
            spans.append([r["phase"], ti, ti])
        spans[-1][2] = ti
    return spans


def label_phases(fig, ax, spans):
    """Each phase's name at the top of the frame, at its start: a name that would overlap the one
    before it goes one row lower, and one at the right edge is set to the left of its line."""
    renderer = fig.canvas.get_renderer()
    frame = ax.get_window_extent(renderer)
    rows = []  # the right end (pixels) of the last label in each row
    for name, start, _ in spans:
        x = ax.transData.transform((start, 0))[0]
        right_edge = x > frame.x1 - 40
        for row in range(len(rows) + 1):
            text = ax.annotate(name, (start, 1.0), xycoords=("data", "axes fraction"),
                               xytext=(-3 if right_edge else 3, -3 - 11 * row),
                               textcoords="offset points", fontsize=8, va="top",
                               ha="right" if right_edge else "left", color="dimgrey")
            box = text.get_window_extent(renderer)
            if row == len(rows) or rows[row] < box.x0 - 4:
                if row == len(rows):
                    rows.append(box.x1)
                rows[row] = box.x1
                break
            text.remove()
    return len(rows)


def draw_counts(ax, rows, t):
    for f in "123":
        ax.plot(t, [int(r["F" + f]) for r in rows], color=COLOURS[f], label="F" + f)
    ax.set_ylabel("motor counts")
    ax.legend(loc="lower right", fontsize=8)


def draw_pressure(ax, rows, t, summary):
    thresholds = False
    for f in "123":
        ax.plot(t, [float(r["p%s_kpa" % f]) for r in rows], color=COLOURS[f], label="F" + f)
        # Absent from a database of fake trials, whose params hold only the overrides.
        th = summary.get("params", {}).get("thresholds", {}).get("F" + f)
        if isinstance(th, dict) and "readjust_kpa" in th and "safety_kpa" in th:
            ax.axhline(th["readjust_kpa"], color=COLOURS[f], ls="--", lw=0.8)
            ax.axhline(th["safety_kpa"], color=COLOURS[f], ls=":", lw=0.8)
            thresholds = True
    readjusted = stopped = False
    x_lo, x_hi = t[0], t[-1]
    for r, ti in zip(rows, t):
        for ev in filter(None, r["events"].split(";")):
            action, reason, finger = ev.split(":")
            colour = COLOURS.get(finger, "black")
            p = float(r["p%s_kpa" % finger]) if finger in COLOURS else 0.0
            if action == "readjust":
                ax.plot(ti, p, marker="^", ms=3, color=colour, ls="none")
                readjusted = True
            elif action == "stop":
                ax.plot(ti, p, marker="X", ms=10, color="red", ls="none")
                stopped = True
                # Kept inside the frame: to the left of the cross in the right part of the plot.
                left = ti > x_lo + 0.6 * (x_hi - x_lo)
                ax.annotate("stop F%s: %s" % (finger, reason), (ti, p), fontsize=8,
                            xytext=(-8 if left else 8, 6), textcoords="offset points",
                            ha="right" if left else "left", color="red",
                            annotation_clip=True)
    handles = [Line2D([], [], color=COLOURS[f], label="F" + f) for f in "123"]
    if thresholds:
        handles += [Line2D([], [], color="grey", ls="--", lw=0.8, label="readjust threshold"),
                    Line2D([], [], color="grey", ls=":", lw=0.8, label="safety threshold")]
    if readjusted:
        handles.append(Line2D([], [], color="grey", marker="^", ms=4, ls="none",
                              label="readjustment"))
    if stopped:
        handles.append(Line2D([], [], color="red", marker="X", ms=7, ls="none", label="stop"))
    ax.legend(handles=handles, loc="upper right", fontsize=7, ncol=2, framealpha=0.85)
    ax.set_ylabel("max pressure (kPa)")
    top = max(float(r["p%s_kpa" % f]) for r in rows for f in "123")
    ax.set_ylim(top=max(ax.get_ylim()[1], 1.45 * top))  # room for the legend above the lines


def draw_displacement(ax, rows, t, summary):
    """Object position minus the fingertips' centroid (world frame), relative to its value when
    the task starts, from the lift on: what slip changes (the task's planned rolling too)."""
    columns = ["tip%s_%s_m" % (f, a) for f in "123" for a, _ in AXES]
    if not all(c in rows[0] for c in columns) or any(
            math.isnan(number(r[c])) for r in rows for c in columns):
        ax.text(0.5, 0.5, "no fingertip positions in series.csv\n(a series stored in a results "
                "database keeps none; a re-run or fingerbench run records them)",
                transform=ax.transAxes, ha="center", va="center", fontsize=8, color="dimgrey")
        ax.set_yticks([])
        ax.set_ylabel("object vs fingertips")
        return
    relative = []
    for r in rows:
        centroid = [sum(number(r["tip%s_%s_m" % (f, a)]) for f in "123") / 3.0 for a, _ in AXES]
        relative.append([1e3 * (number(r["%s_m" % a]) - c) for (a, _), c in zip(AXES, centroid)])
    start = next((i for i, r in enumerate(rows) if r["phase"] == "task"), None)
    first = next((i for i, r in enumerate(rows) if r["phase"] != "close"), 0)
    reference = relative[start if start is not None else first]
    shown = range(first, len(rows))
    ts = [t[i] for i in shown]
    for k, (a, colour) in enumerate(AXES):
        ax.plot(ts, [relative[i][k] - reference[k] for i in shown], color=colour, lw=1,
                label="world " + a)
    ax.plot(ts, [math.dist(relative[i], reference) for i in shown], color="black", lw=1.3,
            label="distance")
    slip = summary.get("metrics", {}).get("slip_mm")
    title = "object relative to the fingertips' centroid, from the %s" % (
        "task's start" if start is not None else "lift (no task)")
    if isinstance(slip, (int, float)):
        title += "; the trial's slip_mm (against the planned change): %.2f mm" % slip
    ax.set_title(title, fontsize=8, loc="left")
    ax.axhline(0.0, color="grey", lw=0.5)
    ax.set_ylabel("displacement (mm)")
    ax.legend(loc="upper left", fontsize=7, ncol=4, framealpha=0.85)
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + 0.3 * (hi - lo))  # room for the legend


def main(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(folder, "series.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError("series.csv has no rows")
    t = [float(r["time_s"]) for r in rows]
    fig, (ax_counts, ax_p, ax_d) = plt.subplots(
        3, 1, sharex=True, figsize=(9, 9.5), gridspec_kw={"height_ratios": [1, 1.15, 0.85]})
    draw_counts(ax_counts, rows, t)
    draw_pressure(ax_p, rows, t, summary)
    draw_displacement(ax_d, rows, t, summary)
    spans = phases(rows, t)
    for _, start, _ in spans[1:]:
        for ax in (ax_counts, ax_p, ax_d):
            ax.axvline(start, color="grey", lw=0.5)
    ax_d.set_xlabel("time (s)")
    ax_d.set_xlim(t[0], t[-1] + 0.01 * (t[-1] - t[0]))
    stop = summary.get("stop_finger")
    fig.suptitle("%s: %s, policy %s: %s%s" % (
        summary["scenario"], summary.get("object", "?"), summary["policy"], summary["outcome"],
        "" if stop is None else " (F%d)" % stop))
    fig.tight_layout()
    # Headroom for the phase names (after the layout, which sets the frame's size).
    lo, hi = ax_counts.get_ylim()
    label_rows = label_phases(fig, ax_counts, spans)
    ax_counts.set_ylim(lo, hi + (0.12 + 0.09 * label_rows) * (hi - lo))
    tmp = os.path.join(folder, ".figure.png.tmp")
    fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    os.replace(tmp, os.path.join(folder, "figure.png"))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    failed = 0
    for folder in sys.argv[1:]:
        try:
            main(folder)
        except (OSError, KeyError, ValueError) as e:  # the other folders still get their figure
            print("figure6.py: %s: %s" % (folder, e), file=sys.stderr)
            failed += 1
    sys.exit(1 if failed else 0)
