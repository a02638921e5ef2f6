#!/usr/bin/python3
"""Screenshots of the replay page of each paper experiment at its decisive moment, for the README:
the first stop (the policy's decision), else the completion, else the end of the task.

usage: results/viewer/screenshots.py FINGERBENCH OUT_DIR
Runs `FINGERBENCH run --scenario paper-X --view` into OUT_DIR/paper-X/ and writes
OUT_DIR/replay-paper-X.png with headless Chromium (software WebGL).
"""
import json
import os
import shutil
import struct
import subprocess
import sys

SCENARIOS = ("paper-cylinder", "paper-sphere", "paper-box")


def header_of(path):
    data = open(path, "rb").read()
    n = struct.unpack("<I", data[12:16])[0]
    return json.loads(data[16:16 + n])


def decisive_time(header):
    events = header["events"]
    for action in ("stop", "complete"):
        hits = [e for e in events if e["action"] == action]
        if hits:
            return hits[0]["time_s"], action
    return header["trial"]["timeline"]["task_end_s"], "task end"


def main(fingerbench, out):
    chromium = shutil.which("chromium")
    if not chromium:
        sys.exit("chromium is not installed")
    for scenario in SCENARIOS:
        folder = os.path.join(out, scenario)
        subprocess.run([fingerbench, "run", "--scenario", scenario, "--out", folder, "--no-figure",
                        "--view"], check=True, stdout=subprocess.DEVNULL)
        t, what = decisive_time(header_of(os.path.join(folder, "replay.bin")))
        png = os.path.join(out, "replay-%s.png" % scenario)
        profile = png + ".profile"
        subprocess.run([chromium, "--headless", "--no-sandbox", "--enable-unsafe-swiftshader",
                        "--hide-scrollbars", "--user-data-dir=" + profile, "--window-size=1280,720",
                        "--screenshot=" + png,
                        "file://%s#t=%.4f" % (os.path.abspath(os.path.join(folder, "replay.html")), t + 1e-3)],
                       check=True, capture_output=True)
        shutil.rmtree(profile, ignore_errors=True)
        print("%s: %s at %.2f s -> %s" % (scenario, what, t, png))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
