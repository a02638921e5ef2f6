#!/usr/bin/python3
"""Generates the example tactile log and trajectory shipped in examples/.

The log is a synthetic 30 Hz recording of the paper's PPS RoboTouch pads (162 tactels) while a
hand holds a cylinder, scripted so that a replay with examples/thresholds-cylinder.yaml
(readjust 10/10/20 kPa, safety 5/5/10 kPa, change 15 kPa) exercises the algorithm's branches:

  frames   0-49   steady grasp: every finger above its readjustment threshold (accept, advance)
  frames  50-59   F2 slips below 10 kPa and recovers after a few torque increments
  frames  90-139  F3 sags to 16.1 kPa and stays there: increments are spent with the pressure
                  still above its safety threshold, so the task goes on
  frames 150-     F1 loses its contact down to 4.2 kPa: increments spent below 5 kPa, the task
                  stops on weak contact

Pressures are on the sensor's 0.7 kPa grid. Each finger's peak tactel carries the scripted level
exactly (so the per-finger maximum is the script); the other tactels fall off around it with a
little seeded noise and always stay below the peak. Deterministic: same script, same bytes.

Usage: /usr/bin/python3 examples/make_example_log.py [OUTPUT_DIR]   (default: examples/)
"""

import math
import os
import random
import sys

RATE_HZ = 30.0
FRAMES = 180
QUANTUM_KPA = 0.7
SEED = 20240611

# PPS RoboTouch layout in core::TactileLayout::pps_robotouch() order: (name, rows, cols).
PADS = [
    ("F1-inner", 6, 4), ("F1-outer", 11, 2),
    ("F2-inner", 6, 4), ("F2-outer", 11, 2),
    ("F3-inner", 6, 4), ("F3-outer", 11, 2),
    ("palm", 6, 4),
]


def ramp(frame, start, end, level_from, level_to):
    """Level in quanta moving by one quantum per frame from level_from towards level_to."""
    if frame < start:
        return level_from
    step = 1 if level_to > level_from else -1
    return level_from + step * min(frame - start, abs(level_to - level_from)) if frame < end \
        else level_to


def finger_levels(frame):
    """Scripted per-finger maximum pressure of a frame, in quanta of 0.7 kPa."""
    f1 = 20  # 14.0 kPa
    f2 = 19  # 13.3 kPa
    f3 = 37  # 25.9 kPa
    if 50 <= frame < 57:
        f2 = 19 - (frame - 49)          # down to 12 quanta = 8.4 kPa
    elif 57 <= frame < 61:
        f2 = 12 + (frame - 56)          # back up to 16 quanta = 11.2 kPa
    elif frame >= 61:
        f2 = 16
    if 90 <= frame < 140:
        f3 = ramp(frame, 90, 140, 37, 23)   # sags to 23 quanta = 16.1 kPa
    elif frame >= 140:
        f3 = ramp(frame, 140, FRAMES, 23, 33)  # recovers to 23.1 kPa
    if frame >= 150:
        f1 = ramp(frame, 150, FRAMES, 20, 6)   # loses contact down to 4.2 kPa
    return [f1, f2, f3]


def pad_pressures(rows, cols, peak_q, peak_cell, spread, rng):
    """Quantised pressures of a pad with a contact of peak_q quanta centred on peak_cell."""
    values = []
    pr, pc = peak_cell
    for r in range(rows):
        for c in range(cols):
            if (r, c) == (pr, pc):
                values.append(peak_q)
                continue
            d2 = (r - pr) ** 2 + (c - pc) ** 2
            q = round(peak_q * 0.8 * math.exp(-d2 / (2.0 * spread * spread))) + rng.choice((-1, 0, 0, 1))
            values.append(max(0, min(q, peak_q - 1)))
    return values


def frame_row(frame, rng):
    levels = finger_levels(frame)
    cells = []
    for name, rows, cols in PADS:
        if name == "palm":
            cells += [rng.choice((0, 0, 0, 1)) for _ in range(rows * cols)]
            continue
        finger = int(name[1]) - 1
        peak = levels[finger]
        if name.endswith("-inner"):
            cells += pad_pressures(rows, cols, peak, (3, 1), 1.2, rng)
        else:  # the distal pad touches the cylinder more lightly
            cells += pad_pressures(rows, cols, max(1, peak * 3 // 10), (2, 0), 1.0, rng)
    time_s = frame / RATE_HZ
    seq = 1000 + frame
    return "%.4f,%d," % (time_s, seq) + ",".join("%.1f" % (q * QUANTUM_KPA) for q in cells)


def header():
    names = ["%s[%d]" % (name, i) for name, rows, cols in PADS for i in range(rows * cols)]
    return "time_s,seq," + ",".join(names)


def write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="ascii", newline="\n") as out:
        out.write(text)
    os.replace(tmp, path)


def trajectory_rows(count):
    """A slow closing-and-lift motion in motor counts (F1, F2, F3, SPREAD)."""
    rows = []
    for i in range(count):
        closing = 90000 + 20 * i
        rows.append("%d,%d,%d,%d" % (closing, closing, closing + 3000, 0))
    return rows


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    rng = random.Random(SEED)
    lines = [header()] + [frame_row(i, rng) for i in range(FRAMES)]
    write_atomically(os.path.join(out_dir, "cylinder-weak-contact.csv"), "\n".join(lines) + "\n")
    traj = ["F1,F2,F3,SPREAD"] + trajectory_rows(FRAMES - 1)
    write_atomically(os.path.join(out_dir, "trajectory-cylinder.csv"), "\n".join(traj) + "\n")


if __name__ == "__main__":
    main()
