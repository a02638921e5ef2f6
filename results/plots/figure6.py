#!/usr/bin/python3
"""The layout of the paper's Figure 6 for one trial folder written by `fingerbench run`:
motor counts over time above, maximum pressure per finger over time below, with each finger's
readjustment (dashed) and safety (dotted) thresholds and the decision events marked.

usage: figure6.py DIR [DIR...]   (reads DIR/series.csv and DIR/summary.json, writes DIR/figure.png;
                                  `fingerbench report` passes the folders of its chosen trials)
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"1": "tab:blue", "2": "tab:orange", "3": "tab:green"}


def main(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    rows = list(csv.DictReader(open(os.path.join(folder, "series.csv"))))
    if not rows:
        raise ValueError("series.csv has no rows")
    t = [float(r["time_s"]) for r in rows]
    fig, (ax_counts, ax_p) = plt.subplots(2, 1, sharex=True, figsize=(9, 7))
    for f in "123":
        ax_counts.plot(t, [int(r["F" + f]) for r in rows], color=COLOURS[f], label="F" + f)
        ax_p.plot(t, [float(r["p%s_kpa" % f]) for r in rows], color=COLOURS[f], label="F" + f)
        # Absent from a database of fake trials, whose params hold only the overrides.
        th = summary.get("params", {}).get("thresholds", {}).get("F" + f)
        if isinstance(th, dict) and "readjust_kpa" in th and "safety_kpa" in th:
            ax_p.axhline(th["readjust_kpa"], color=COLOURS[f], ls="--", lw=0.8)
            ax_p.axhline(th["safety_kpa"], color=COLOURS[f], ls=":", lw=0.8)
    # Phase boundaries, as the paper's text describes them (close, lift, task, hold).
    last = None
    for r, ti in zip(rows, t):
        if r["phase"] != last:
            for ax in (ax_counts, ax_p):
                ax.axvline(ti, color="grey", lw=0.5)
            ax_counts.annotate(r["phase"], (ti, 1.0), xycoords=("data", "axes fraction"),
                               fontsize=8, va="top")
            last = r["phase"]
    for r, ti in zip(rows, t):
        for ev in filter(None, r["events"].split(";")):
            action, reason, finger = ev.split(":")
            colour = COLOURS.get(finger, "black")
            p = float(r["p%s_kpa" % finger]) if finger in COLOURS else 0.0
            if action == "readjust":
                ax_p.plot(ti, p, marker="^", ms=3, color=colour, ls="none")
            elif action == "stop":
                ax_p.plot(ti, p, marker="X", ms=10, color="red", ls="none")
                ax_p.annotate("stop F%s: %s" % (finger, reason), (ti, p), fontsize=8,
                              xytext=(5, 5), textcoords="offset points", color="red")
    ax_counts.set_ylabel("motor counts")
    ax_p.set_ylabel("max pressure (kPa)")
    ax_p.set_xlabel("time (s)")
    ax_counts.legend(loc="lower right", fontsize=8)
    ax_p.legend(loc="upper right", fontsize=8)
    stop = summary["stop_finger"]
    fig.suptitle("%s, policy %s: %s%s" % (summary["scenario"], summary["policy"],
                                         summary["outcome"], "" if stop is None else " (F%d)" % stop))
    fig.tight_layout()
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
