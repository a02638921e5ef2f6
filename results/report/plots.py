#!/usr/bin/python3
"""Plots of a fingerbench results database (schema: results/README.md) or of its CSV export.

    /usr/bin/python3 results/report/plots.py results/NAME.sqlite --out DIR [--manifest DIR/plots.json]
        [--outcome-axes REPORT/outcome_axes.json]
    /usr/bin/python3 results/report/plots.py results/NAME.csv --out DIR

Writes PNGs into DIR and, with --manifest, a JSON list of {file, title, caption} that
`fingerbench report` embeds:
  outcome_rates_by_axis.png  success, stop and drop rate (95 % Wilson intervals) per policy against
                           the swept planner error and path length, from the rates that
                           `fingerbench report` computed (--outcome-axes); none when it found
                           neither axis
  heatmap_policy__KEY.png  success, stop and drop rate per policy and level of each swept axis
                           (its zipped companions, e.g. an object's presentation, left out)
  success_vs_friction.png  success rate (95 % Wilson interval) against friction, one line per policy
  slip_by_policy.png       distribution of slip per policy (box plot, points beyond the whiskers)
  stop_quality.png         justified, unjustified and not evaluated stops per policy
Reads only the database (or CSV); needs matplotlib and numpy (Debian's python3-matplotlib).
The Figure-6 plots of chosen trials are drawn by results/plots/figure6.py (`fingerbench report`
writes their folders).
"""
import argparse
import csv
import json
import math
import os
import sqlite3
import sys
import urllib.parse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)
import numpy as np  # noqa: E402

Z95 = 1.959963984540054
MAX_LEVELS = 12  # numeric axes with more distinct values (random axes) are binned
BINS = 10
STOP_OUTCOMES = ("weak_contact_stop", "pressure_change_stop")


def wilson(successes, n, z=Z95):
    """95 % Wilson score interval (estimate, low, high); (nan, 0, 1) when n == 0."""
    if n == 0:
        return float("nan"), 0.0, 1.0
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return p, max(0.0, centre - half), min(1.0, centre + half)


def as_number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def binning(values):
    """A function mapping each value to its level: itself, or for a numeric axis with more than
    MAX_LEVELS distinct values (a random axis), the centre of one of BINS equal-width bins."""
    distinct = set(values)
    numbers = [as_number(v) for v in distinct]
    if len(distinct) <= MAX_LEVELS or any(x is None for x in numbers):
        return lambda v: v
    lo, hi = min(numbers), max(numbers)
    width = (hi - lo) / BINS or 1.0

    def level(v):
        k = min(BINS - 1, int((as_number(v) - lo) / width))
        return "%.3g" % (lo + (k + 0.5) * width)
    return level


def sort_values(values):
    """Numbers numerically, then text."""
    return sorted(values, key=lambda v: (as_number(v) is None, as_number(v) or 0.0, str(v)))


class Trials:
    """One record per trial: policy, object, outcome, metrics and the overrides in force."""

    def __init__(self):
        self.rows = []  # dicts
        self.swept = []  # swept keys, in axis order

    def friction(self, row):
        return row["params"].get("object.friction", row.get("friction_in_force", ""))


def load_database(path):
    t = Trials()
    # mode=rw (never create): a read-only connection to a WAL database would leave its -wal and
    # -shm files behind; this one only reads, and as the last connection it removes them.
    db = sqlite3.connect("file:%s?mode=rw" % urllib.parse.quote(os.path.abspath(path)), uri=True)
    params = {}
    for index, key, value in db.execute("SELECT trial_index, key, value FROM trial_params"):
        params.setdefault(index, {})[key] = value
    columns = {c[1] for c in db.execute("PRAGMA table_info(trials)")}
    # Schema version 1 has no stop quality columns.
    stop = ("stop_evaluated, stop_justified" if "stop_evaluated" in columns else "NULL, NULL")
    query = (
        "SELECT trial_index, policy, object, outcome, slip_mm, goal_error_mm,"
        " max(max_pressure_kpa_f1, max_pressure_kpa_f2, max_pressure_kpa_f3),"
        " readjustments_f1 + readjustments_f2 + readjustments_f3, seed, params_json, " + stop +
        " FROM trials ORDER BY trial_index")
    for r in db.execute(query):
        row = {"trial_index": r[0], "policy": r[1], "object": r[2], "outcome": r[3],
               "slip_mm": r[4], "goal_error_mm": r[5], "peak_pressure_kpa": r[6],
               "readjustments": r[7], "seed": r[8], "params": params.get(r[0], {}),
               "stop_evaluated": r[10], "stop_justified": r[11]}
        try:
            obj = json.loads(r[9]).get("object")
            if isinstance(obj, dict) and "friction" in obj:
                row["friction_in_force"] = repr(float(obj["friction"]))
        except (ValueError, TypeError):
            pass
        if row["outcome"] != "error":  # trials that threw have no results
            t.rows.append(row)
    t.swept = [k for (k,) in db.execute("SELECT key FROM swept_keys ORDER BY position")]
    db.close()
    return t


def load_csv(path):
    t = Trials()
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["outcome"] == "error":
                continue
            params = {k[len("param."):]: v for k, v in r.items() if k.startswith("param.") and v}
            for k in ("object", "policy"):  # trials columns, so no param.object/param.policy
                params.setdefault(k, r[k])
            t.rows.append({"trial_index": int(r["trial_index"]), "policy": r["policy"],
                           "object": r["object"], "outcome": r["outcome"],
                           "slip_mm": as_number(r["slip_mm"]),
                           "goal_error_mm": as_number(r["goal_error_mm"]),
                           "peak_pressure_kpa": as_number(r["peak_pressure_kpa"]),
                           "readjustments": as_number(r["readjustments_total"]),
                           "seed": r["seed"], "params": params,
                           "stop_evaluated": as_number(r.get("stop_evaluated")),
                           "stop_justified": as_number(r.get("stop_justified"))})
    keys = sorted({k for row in t.rows for k in row["params"]})
    t.swept = [k for k in keys if len({row["params"].get(k) for row in t.rows}) > 1]
    return t


class Output:
    def __init__(self, directory):
        self.directory = directory
        self.plots = []

    def save(self, fig, name, title, caption):
        path = os.path.join(self.directory, name)
        temp = path + ".tmp.png"
        fig.savefig(temp, dpi=110, bbox_inches="tight")
        plt.close(fig)
        os.replace(temp, path)
        self.plots.append({"file": name, "title": title, "caption": caption})


def ordered(values):
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen

OUTCOMES = (("success", "success rate"), ("stop", "stop rate"), ("drop", "drop rate"))


def plot_outcome_axes(path, out):
    """Rows: success, stop, drop; one column per axis found; a line per policy."""
    with open(path) as f:
        rates = json.load(f)
    axes = rates.get("axes", [])
    if not axes:
        return
    fig, grid = plt.subplots(len(OUTCOMES), len(axes), figsize=(5.5 * len(axes), 9),
                             squeeze=False, sharey=True)
    for column, axis in enumerate(axes):
        policies = ordered(r["policy"] for r in axis["rates"])
        levels = axis["levels"]
        span = (max(levels) - min(levels)) or 1.0
        for row, (outcome, label) in enumerate(OUTCOMES):
            ax = grid[row][column]
            for k, policy in enumerate(policies):
                points = [r for r in axis["rates"] if r["policy"] == policy and r["trials"] > 0]
                if not points:
                    continue
                shift = (k - (len(policies) - 1) / 2.0) * 0.012 * span  # keeps policies apart
                est = np.array([r[outcome]["estimate"] for r in points])
                low = np.maximum(0.0, est - np.array([r[outcome]["low"] for r in points]))
                high = np.maximum(0.0, np.array([r[outcome]["high"] for r in points]) - est)
                ax.errorbar([r["value"] + shift for r in points], est, yerr=[low, high],
                            marker="o", capsize=3, label=policy)
            ax.set_xticks(levels, ["%g" % v for v in levels])
            if max(levels) <= 0:
                ax.invert_xaxis()  # the error grows to the right
            ax.set_ylim(-0.02, 1.02)
            ax.grid(alpha=0.3)
            if column == 0:
                ax.set_ylabel(label)
            if row == len(OUTCOMES) - 1:
                ax.set_xlabel(axis["title"])
            if row == 0:
                ax.set_title("against " + axis["role"])
    # Beside the panels, never over the data.
    grid[0][-1].legend(title="policy", fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    notes = "".join(" Not shown: %s." % n for n in rates.get("notes", []))
    out.save(fig, "outcome_rates_by_axis.png",
             "Success, stop and drop against " + " and ".join(a["role"] for a in axes),
             "Fraction of trials per policy that completed, stopped or dropped the object, "
             "against each swept axis, pooled over every other axis and the seeds; bars are 95 % "
             "Wilson intervals (policies slightly offset in x)." + notes)


def plot_success_vs_friction(t, out):
    by = {}
    level = binning([t.friction(row) for row in t.rows])
    for row in t.rows:
        mu = as_number(level(t.friction(row)))
        if mu is not None:
            by.setdefault(row["policy"], {}).setdefault(mu, []).append(row["outcome"] == "completed")
    if not by or all(len(v) < 2 for v in by.values()):
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    policies = [p for p in ordered(r["policy"] for r in t.rows) if p in by]
    all_x = [x for p in policies for x in by[p]]
    dodge = 0.012 * ((max(all_x) - min(all_x)) or 1.0)  # keeps coinciding points apart
    for k, policy in enumerate(policies):
        xs = sorted(by[policy])
        shift = (k - (len(policies) - 1) / 2.0) * dodge
        stats = [wilson(sum(by[policy][x]), len(by[policy][x])) for x in xs]
        est = np.array([s[0] for s in stats])
        # Clipped at 0: at 0 % and 100 % the bound equals the estimate up to rounding.
        low = np.maximum(0.0, est - np.array([s[1] for s in stats]))
        high = np.maximum(0.0, np.array([s[2] for s in stats]) - est)
        ax.errorbar([x + shift for x in xs], est, yerr=[low, high], marker="o", capsize=3,
                    label=policy)
    ax.set_xlabel("object friction coefficient")
    ax.set_ylabel("success rate")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(title="policy")
    out.save(fig, "success_vs_friction.png", "Success against friction",
             "Fraction of trials completed per policy and friction coefficient (binned when "
             "drawn at random), pooled over the other axes; bars are 95 % Wilson intervals "
             "(policies slightly offset in x).")


def plot_slip(t, out):
    policies = ordered(r["policy"] for r in t.rows)
    data = [[r["slip_mm"] for r in t.rows if r["policy"] == p and r["slip_mm"] is not None]
            for p in policies]
    if not any(data):
        return
    fig, ax = plt.subplots(figsize=(max(5, 1.2 * len(policies) + 2), 4.5))
    ax.boxplot(data, labels=policies, showfliers=True)
    values = [v for d in data for v in d if v > 0]
    if values and max(values) / max(min(values), 1e-9) > 1e3:
        ax.set_yscale("log")
    ax.set_ylabel("slip (mm)")
    ax.grid(alpha=0.3, axis="y")
    out.save(fig, "slip_by_policy.png", "Slip distributions",
             "Object slip relative to the fingertips over the task, per policy (box: quartiles, "
             "line: median, whiskers: 1.5 IQR).")


def plot_stop_quality(t, out):
    """Stacked bars per policy: justified, unjustified and not evaluated stops."""
    stops = [r for r in t.rows if r["outcome"] in STOP_OUTCOMES]
    if not stops:
        return
    policies = ordered(r["policy"] for r in stops)
    kinds = [("justified", "tab:green"), ("unjustified", "tab:red"),
             ("not evaluated", "tab:grey")]

    def kind(r):
        if r["stop_evaluated"] is None or r["stop_evaluated"] == 0:
            return "not evaluated"
        return "justified" if r["stop_justified"] else "unjustified"
    counts = {k: [sum(1 for r in stops if r["policy"] == p and kind(r) == k) for p in policies]
              for k, _ in kinds}
    fig, ax = plt.subplots(figsize=(max(5, 1.2 * len(policies) + 2), 4.5))
    bottom = np.zeros(len(policies))
    for k, colour in kinds:
        ax.bar(policies, counts[k], bottom=bottom, color=colour, label=k)
        bottom += np.array(counts[k])
    for i, p in enumerate(policies):
        n = counts["justified"][i] + counts["unjustified"][i]
        if n:
            est, low, high = wilson(counts["justified"][i], n)
            ax.annotate("%.0f%% [%.0f, %.0f]" % (100 * est, 100 * low, 100 * high),
                        (i, bottom[i]), ha="center", va="bottom", fontsize=8)
    ax.set_ylim(0, 1.2 * max(bottom))  # room for the labels
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.set_ylabel("stops")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(loc="upper right", fontsize=8)
    out.save(fig, "stop_quality.png", "Stop quality",
             "Stops per policy by the verdict of their counterfactual continuation without stops: "
             "justified (it dropped the object or slipped beyond the tolerance), unjustified, or "
             "not evaluated. Labels: justified share of the evaluated stops with its 95 % Wilson "
             "interval.")


def value_of(t, row, key):
    if key == "policy":
        return row["params"].get("policy", row["policy"])
    if key == "object":
        return row["params"].get("object", row["object"])
    if key == "seed":
        return str(row["seed"])
    return row["params"].get(key)


def vector_length_mm(text):
    """"[x, y, z]" in metres -> its length in mm (how a path is swept), else None."""
    text = (text or "").strip()
    if not (text.startswith("[") and text.endswith("]")):
        return None
    parts = [as_number(x) for x in text[1:-1].split(",")]
    if len(parts) != 3 or any(x is None for x in parts):
        return None
    return round(1e3 * math.sqrt(sum(x * x for x in parts)), 6)


def is_function_of(t, a, b):
    """True when every trial with the same value of key a has the same value of key b."""
    seen = {}
    for r in t.rows:
        va, vb = value_of(t, r, a), value_of(t, r, b)
        if seen.setdefault(va, vb) != vb:
            return False
    return True


def heatmap_axes(t):
    """The swept axes worth a policy x axis heatmap, in axis order, each with its companions:
    the keys zipped with it (functions of its value, e.g. an object's presentation, a path's
    step count), which would only repeat it. Policy and seed are no axes here; a random axis
    (more than MAX_LEVELS values) has no companions, since any key is a function of it."""
    axes = []  # [key, [companion keys]]
    for k in t.swept:
        if k in ("seed", "policy") or len({value_of(t, r, k) for r in t.rows}) < 2:
            continue
        owner = next((a for a in axes
                      if len({value_of(t, r, a[0]) for r in t.rows}) <= MAX_LEVELS
                      and is_function_of(t, a[0], k)), None)
        if owner is None:
            axes.append([k, []])
        else:
            owner[1].append(k)
    return axes


def axis_levels(t, key, titles):
    """(level of a row, ordered levels, axis label, binned): numbers (binned when drawn at random) in
    ascending order, or by growing size when all are <= 0 (an error that grows to the right, as
    in the outcome figure); a path vector by its length in mm; text in plan order."""
    raw = [value_of(t, r, key) for r in t.rows]
    binned = len(set(raw)) > MAX_LEVELS
    lengths = [vector_length_mm(v) for v in raw]
    if all(x is not None for x in lengths):
        def length(row):
            return "%g" % vector_length_mm(value_of(t, row, key))
        levels = sorted({length(r) for r in t.rows}, key=float)
        return length, levels, titles.get(key, "%s (length, mm)" % key), False
    level = binning(raw)
    values = ordered(level(v) for v in raw)
    if all(as_number(v) is not None for v in values):
        numbers = [as_number(v) for v in values]
        grows = max(numbers) <= 0
        values = sorted(values, key=lambda v: (abs(as_number(v)), as_number(v)) if grows
                        else as_number(v))
    return (lambda row: level(value_of(t, row, key))), values, titles.get(key, key), binned


def plot_policy_heatmaps(t, out, titles):
    """One figure per swept axis: success, stop and drop rate per policy (rows) and level
    (columns), pooled over every other axis and the seeds."""
    policies = ordered(value_of(t, r, "policy") for r in t.rows)
    for key, companions in heatmap_axes(t):
        level, levels, label, binned = axis_levels(t, key, titles)
        column = {v: j for j, v in enumerate(levels)}
        row_of = {p: i for i, p in enumerate(policies)}
        n = np.zeros((len(policies), len(levels)))
        counts = {o: np.zeros_like(n) for o, _ in OUTCOMES}
        for r in t.rows:
            i, j = row_of[value_of(t, r, "policy")], column[level(r)]
            n[i, j] += 1
            counts["success"][i, j] += r["outcome"] == "completed"
            counts["stop"][i, j] += r["outcome"] in STOP_OUTCOMES
            counts["drop"][i, j] += r["outcome"] == "dropped"
        side_by_side = len(levels) <= 6
        # Compact, so that the text stays legible when a narrow page scales the image down.
        cell_w = 0.5
        width = len(levels) * cell_w + 0.9
        height = 0.34 * len(policies) + 1.4
        names = [str(v) for v in levels]
        # Long labels (object names) are turned so that neighbours cannot overlap.
        turn = max(len(x) for x in names) * 0.075 > cell_w
        if turn:
            height += 0.06 * max(len(x) for x in names)
        fig, panels = plt.subplots(
            1 if side_by_side else len(OUTCOMES), len(OUTCOMES) if side_by_side else 1,
            figsize=(3 * width + 0.8, height) if side_by_side else (width + 1.2, 3 * height),
            squeeze=False, constrained_layout=True)
        panels = panels.flatten()
        uniform_n = len({int(x) for x in n.flatten() if x > 0}) == 1
        for ax, (outcome, name) in zip(panels, OUTCOMES):
            rate = np.where(n > 0, counts[outcome] / np.maximum(n, 1), np.nan)
            im = ax.imshow(rate, aspect="auto", vmin=0, vmax=1, cmap="viridis")
            ax.set_title(name, fontsize=10)
            ax.set_xticks(range(len(levels)), names, fontsize=8, rotation=35 if turn else 0,
                          ha="right" if turn else "center",
                          rotation_mode="anchor" if turn else "default")
            ax.set_yticks(range(len(policies)), policies if ax is panels[0] or not side_by_side
                          else [""] * len(policies), fontsize=8)
            if not side_by_side:
                ax.set_xlabel(label, fontsize=8)
            if len(levels) * len(policies) <= 150:
                for i in range(len(policies)):
                    for j in range(len(levels)):
                        if n[i, j] == 0:
                            continue
                        text = "%.0f%%" % (100 * rate[i, j])
                        if not uniform_n:
                            text += "\nn=%d" % n[i, j]
                        ax.text(j, i, text, ha="center", va="center", fontsize=8,
                                color="white" if rate[i, j] < 0.6 else "black")
        fig.colorbar(im, ax=list(panels), label="rate", shrink=0.9)
        if side_by_side:
            fig.supxlabel(label, fontsize=9)
        per_cell = ("%d trials per cell" % int(n.max())) if uniform_n else "n per cell"
        zipped = (" Zipped with it (one value per level, not drawn apart): %s." %
                  ", ".join(companions)) if companions else ""
        out.save(fig, "heatmap_policy__%s.png" % key.replace(".", "_"),
                 "Outcomes per policy over %s" % label,
                 "Success, stop and drop rate per policy and level of %s, pooled over every other "
                 "axis and the seeds (%s%s).%s" % (
                     key, per_cell, "; drawn at random: %d equal-width bins, labelled by their "
                     "centres" % BINS if binned else "", zipped))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("input", help="results database (.sqlite) or CSV export (.csv)")
    parser.add_argument("--out", required=True, help="directory for the PNG files")
    parser.add_argument("--manifest", help="write the list of plots as JSON here")
    parser.add_argument("--outcome-axes",
                        help="the rates against planner error and path length (outcome_axes.json "
                             "of `fingerbench report`): drawn first")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    t = load_csv(args.input) if args.input.endswith(".csv") else load_database(args.input)
    out = Output(args.out)
    titles = {}  # axis titles of the outcome figure, by key
    if args.outcome_axes:
        plot_outcome_axes(args.outcome_axes, out)
        with open(args.outcome_axes) as f:
            titles = {a["key"]: a["title"] for a in json.load(f).get("axes", [])}
    if t.rows:
        plot_policy_heatmaps(t, out, titles)
        plot_success_vs_friction(t, out)
        plot_slip(t, out)
        plot_stop_quality(t, out)
    if args.manifest:
        temp = args.manifest + ".tmp"
        with open(temp, "w") as f:
            json.dump(out.plots, f, indent=1)
        os.replace(temp, args.manifest)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
