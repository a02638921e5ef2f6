#!/usr/bin/python3
"""The layout of the paper's Figure 6 for one trial folder written by `fingerbench run`:
motor counts over time above, maximum pressure per finger over time below, with each finger's
readjustment (dashed) and safety (dotted) thresholds and the decision events marked.

usage: figure6.py DIR   (reads DIR/series.csv and DIR/summary.json, writes DIR/figure.png)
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
        sys.exit("figure6.py: %s/series.csv has no rows" % folder)
    t = [float(r["time_s"]) for r in rows]
    fig, (ax_counts, ax_p) = plt.subplots(2, 1, sharex=True, figsize=(9, 7))
    for f in "123":
        ax_counts.plot(t, [int(r["F" + f]) for r in rows], color=COLOURS[f], label="F" + f)
        ax_p.plot(t, [float(r["p%s_kpa" % f]) for r in rows], color=COLOURS[f], label="F" + f)
        th = summary["params"]["thresholds"]["F" + f]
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
    os.replace(tmp, os.path.join(folder, "figure.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
