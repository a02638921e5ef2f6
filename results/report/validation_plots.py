#!/usr/bin/python3
"""Figures of a fingerbench validation run (`fingerbench validate`).

    /usr/bin/python3 results/report/validation_plots.py DIR/validation.json --out DIR/figures

Reads the validation.json that validate/src/report.cpp writes: {"checks": [{"name", "passed",
"measured_text", "goal_text", "error"?, "figure": {"kind", "title", "xlabel", "ylabel",
"categories", "log_y", "goal_band": [lo, hi] or null, "series": [{"label", "x", "y", "lo",
"hi"}]}}, ...], ...}; numbers that could not be measured are null. Writes OUT/<name>.png, one
figure per check:
  kind "lines"   a line with markers per series
  kind "points"  markers only
  kind "bars"    grouped bars, x = index into "categories" (x as-is when there are none)
lo/hi (absolute bounds of y, when present) become error bars, goal_band a shaded green band,
log_y a log y axis; the title starts with PASS (green) or FAIL (red) and the check's name. A
check without series (or only nulls) gets a small figure stating its measurement and verdict.
Needs only matplotlib (Debian's python3-matplotlib). Exits non-zero with a one-line message on
stderr when the JSON cannot be read; a figure that cannot be drawn is a warning on stderr.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)

SIZE, DPI = (7.0, 4.0), 110
PASS_COLOUR, FAIL_COLOUR = "#070", "#b00"
LONG_LABEL = 6  # category labels longer than this (characters) are rotated


def num(v):
    """A JSON number as a float; null, strings and the like are NaN."""
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def nums(values):
    return [num(v) for v in values] if isinstance(values, list) else []


def series_data(s, gaps):
    """(label, x, y, yerr or None) of one series, yerr = [y - lo, hi - y] with missing or
    negative parts 0. Points with a non-finite x are dropped, and those with a non-finite y too
    unless gaps (a line keeps them as NaN, a gap)."""
    x, y = nums(s.get("x")), nums(s.get("y"))
    lo, hi = nums(s.get("lo")), nums(s.get("hi"))
    bounds = len(y) > 0 and len(lo) == len(y) and len(hi) == len(y)
    keep = [i for i in range(min(len(x), len(y)))
            if math.isfinite(x[i]) and (gaps or math.isfinite(y[i]))]

    def part(d):
        return d if math.isfinite(d) and d > 0 else 0.0

    yerr = [[part(y[i] - lo[i]) for i in keep], [part(hi[i] - y[i]) for i in keep]] if bounds \
        else None
    return str(s.get("label") or ""), [x[i] for i in keep], [y[i] for i in keep], yerr


def title_of(check):
    verdict = "PASS" if check.get("passed") else "FAIL"
    colour = PASS_COLOUR if check.get("passed") else FAIL_COLOUR
    return verdict + " " + str(check.get("name", "?")), colour


def draw_note(check, path):
    """The figure of a check with nothing to plot: its measurement and verdict as text."""
    head, colour = title_of(check)
    lines = ["measured " + str(check.get("measured_text") or "(none)"),
             "goal " + str(check.get("goal_text") or "(none)")]
    if check.get("error"):
        lines.append("error: " + str(check["error"]))
    fig = plt.figure(figsize=(SIZE[0], 1.4), dpi=DPI)
    fig.text(0.02, 0.75, head, color=colour, fontsize=12, weight="bold", va="center")
    fig.text(0.02, 0.35, "\n".join(lines), fontsize=9, va="center", wrap=True)
    fig.savefig(path)
    plt.close(fig)


def draw_band(ax, band, log_y):
    """The goal band; a missing (or, on a log axis, non-positive) end extends to the axis edge."""
    lo, hi = (num(band[0]), num(band[1])) if isinstance(band, list) and len(band) == 2 else (
        math.nan, math.nan)
    if not (math.isfinite(lo) or math.isfinite(hi)):
        return False
    bottom, top = ax.get_ylim()
    open_lo = not math.isfinite(lo) or (log_y and lo <= 0)
    open_hi = not math.isfinite(hi)
    lo, hi = (bottom if open_lo else lo), (top if open_hi else hi)
    ax.axhspan(min(lo, hi), max(lo, hi), color="#2ca02c", alpha=0.15, lw=0, label="goal", zorder=0)
    new_bottom, new_top = ax.get_ylim()  # an open end stays at the data's edge
    ax.set_ylim(bottom if open_lo else new_bottom, top if open_hi else new_top)
    return True


def draw_check(check, path):
    fig_spec = check.get("figure") or {}
    kind = fig_spec.get("kind", "lines")
    data = [series_data(s, gaps=kind == "lines")
            for s in fig_spec.get("series") or [] if isinstance(s, dict)]
    data = [d for d in data if any(math.isfinite(v) for v in d[2])]  # series with something
    if not data:
        draw_note(check, path)
        return
    categories = [str(c) for c in fig_spec.get("categories") or []]
    log_y = bool(fig_spec.get("log_y"))
    fig, ax = plt.subplots(figsize=SIZE, dpi=DPI)
    xs_all = sorted({v for d in data for v in d[1]})
    step = min([b - a for a, b in zip(xs_all, xs_all[1:])] or [1.0])  # bar slot: nearest x gap
    width = 0.8 * step / len(data)
    positive = False
    for k, (label, x, y, yerr) in enumerate(data):
        label = label or ("series %d" % (k + 1) if len(data) > 1 else None)
        positive = positive or any(math.isfinite(v) and v > 0 for v in y)
        if kind == "bars":
            xs = [v + (k - (len(data) - 1) / 2) * width for v in x]
            ax.bar(xs, y, width=width, yerr=yerr, capsize=3, label=label,
                   error_kw={"elinewidth": 1})
        else:
            fmt = "o" if kind == "points" else "o-"
            ax.errorbar(x, y, yerr=yerr, fmt=fmt, ms=4, lw=1.2, capsize=3, label=label)
    if log_y and positive:
        ax.set_yscale("log", nonpositive="clip" if kind == "bars" else "mask")  # bars from 0
    band = draw_band(ax, fig_spec.get("goal_band"), log_y and positive)
    if categories:
        ax.set_xticks(range(len(categories)))
        long_labels = max(len(c) for c in categories) > LONG_LABEL or len(categories) > 10
        ax.set_xticklabels(categories, rotation=30 if long_labels else 0,
                           ha="right" if long_labels else "center", fontsize=8)
    ax.set_xlabel(str(fig_spec.get("xlabel") or ""))
    ax.set_ylabel(str(fig_spec.get("ylabel") or ""))
    head, colour = title_of(check)
    title = str(fig_spec.get("title") or "")
    ax.set_title(head + (": " + title if title else ""), color=colour, fontsize=10)
    ax.grid(True, alpha=0.3)
    if (len(data) > 1 or band) and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json", help="validation.json of a validation run")
    parser.add_argument("--out", required=True, help="folder for the PNGs")
    args = parser.parse_args()
    try:
        with open(args.json, encoding="utf-8") as f:
            checks = json.load(f)["checks"]
        if not isinstance(checks, list):
            raise ValueError('"checks" is not a list')
        os.makedirs(args.out, exist_ok=True)
    except (OSError, ValueError, KeyError, TypeError) as e:
        print("validation_plots.py: cannot read %s: %s" % (args.json, e), file=sys.stderr)
        return 1
    for check in checks:
        if not isinstance(check, dict):
            continue
        name = str(check.get("name") or "unnamed").replace("/", "_")
        try:
            draw_check(check, os.path.join(args.out, name + ".png"))
        except Exception as e:  # one bad figure must not cost the others
            plt.close("all")
            print("validation_plots.py: warning: %s not drawn: %s" % (name, e), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
