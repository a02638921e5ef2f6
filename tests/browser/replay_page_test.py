#!/usr/bin/python3
"""The replay page in a real browser (ctest label `browser`): headless Chromium renders
`fingerbench view` pages of two short simulated trials and the screenshots' pixels are checked.

  * paper-cylinder before contact (#t in the close phase) and during the task: the hand and the
    object are drawn where the page's camera projects them, no tactel is coloured before contact
    and pressed tactels are during the task (the recorded frame says they are pressed);
  * paper-cylinder without its table (the tin falls away before the fingers close: no contact
    at all): no tactel is coloured at its end;
  * no page reports an error (the page's own #errors/#probe list and Chromium's console log).

usage: replay_page_test.py --fingerbench PATH --out DIR   (screenshots are kept in DIR)
Exit 77 (ctest SKIP_RETURN_CODE) when chromium is not installed.
"""
import argparse
import colorsys
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import time
from array import array

SKIP = 77
WINDOW = (1400, 800)
BACKGROUND = (0.93, 0.945, 0.96)  # replay.js scene.background


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def read_replay(path):
    data = open(path, "rb").read()
    if data[:8] != b"FBREPLAY":
        fail(path + ": no FBREPLAY magic")
    n = struct.unpack("<I", data[12:16])[0]
    header = json.loads(data[16:16 + n])
    frames = array("f")
    frames.frombytes(data[(16 + n + 3) // 4 * 4:])
    return header, frames


def pressed_tactels(header, frames, t):
    """Tactels above 0.35 kPa in the last frame at or before t (what the page shows)."""
    size = header["frame_size"]
    chan = {c["name"]: c for c in header["channels"]}
    frame = 0
    for i in range(header["frame_count"]):
        if frames[i * size] <= t:
            frame = i
    tact = chan["tactels_kpa"]
    base = frame * size + tact["offset"]
    return sum(1 for k in range(tact["count"]) if frames[base + k] > 0.35)


def render(chromium, page, t, png, log):
    """Screenshot of page at #t (and its DOM); returns the page's probe and the console log."""
    profile = png + ".profile"
    shutil.rmtree(profile, ignore_errors=True)
    cmd = [chromium, "--headless", "--no-sandbox", "--enable-unsafe-swiftshader",
           "--use-angle=swiftshader", "--hide-scrollbars", "--user-data-dir=" + profile,
           "--enable-logging=stderr", "--v=0", "--window-size=%d,%d" % WINDOW,
           "--screenshot=" + png, "--dump-dom",
           "file://" + os.path.abspath(page) + "#t=%.3f&probe=1" % t]
    started = time.time()
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    shutil.rmtree(profile, ignore_errors=True)
    with open(log, "w") as f:
        f.write(" ".join(cmd) + "\n" + run.stderr)
    if run.returncode != 0 or not os.path.exists(png):
        fail("chromium exited %d without %s; see %s" % (run.returncode, png, log))
    match = re.search(r'<pre id="probe"[^>]*>([^<]*)</pre>', run.stdout)
    if not match or not match.group(1):
        fail("%s: the page wrote no probe (did its script run?); see %s" % (page, log))
    probe = json.loads(match.group(1).replace("&amp;", "&").replace("&lt;", "<")
                       .replace("&gt;", ">").replace("&quot;", '"'))
    console = [line for line in run.stderr.splitlines() if "CONSOLE" in line]
    print("  %s at t=%.2f s: %.1f s in chromium, page loaded in %.0f ms" %
          (os.path.basename(png), t, time.time() - started, probe["load_ms"]))
    return probe, console


def check_no_errors(probe, console, what):
    if probe["errors"]:
        fail(what + ": the page reports errors: " + "; ".join(probe["errors"]))
    # Chromium logs every console message; GL driver performance notes are not the page's.
    bad = [l for l in console if re.search(r"Uncaught|[Ee]rror", l) and "GL Driver Message" not in l]
    if bad:
        fail(what + ": console errors:\n" + "\n".join(bad))


def load_pixels(png):
    from PIL import Image
    image = Image.open(png).convert("RGB")
    return image, image.load()


def rgb(px, x, y):
    return tuple(v / 255.0 for v in px[x, y])


def is_pad_colour(c):
    h, s, v = colorsys.rgb_to_hsv(*c)
    return s > 0.5 and v > 0.35


def is_hand(c):  # the links' slate grey, lit: dark and cool
    return max(c) < 0.5 and c[2] >= c[0] - 0.02


def is_object(c):  # the beige tin, half transparent over the background, table or links
    return c[0] - c[2] > 0.05 and not is_pad_colour(c)


def canvas_box(probe, image):
    x, y, w, h = probe["canvas"]
    d = probe["dpr"]
    return (max(0, int(x * d)), max(0, int(y * d)),
            min(image.width, int((x + w) * d)), min(image.height, int((y + h) * d)))


def count_pad_pixels(probe, image, px):
    x0, y0, x1, y1 = canvas_box(probe, image)
    return sum(1 for y in range(y0, y1, 1) for x in range(x0, x1, 1) if is_pad_colour(rgb(px, x, y)))


def share_near(probe, image, px, point, radius, predicate):
    d = probe["dpr"]
    cx, cy = int(point[0] * d), int(point[1] * d)
    x0, y0, x1, y1 = canvas_box(probe, image)
    if not (x0 <= cx < x1 and y0 <= cy < y1):
        return None
    hits = total = 0
    for y in range(cy - radius, cy + radius + 1):
        for x in range(cx - radius, cx + radius + 1):
            if x0 <= x < x1 and y0 <= y < y1 and (x - cx) ** 2 + (y - cy) ** 2 <= radius ** 2:
                total += 1
                hits += predicate(rgb(px, x, y))
    return hits / max(1, total)


def check_hand(probe, image, px, what):
    share = share_near(probe, image, px, probe["palm"], 6, is_hand)
    if share is None:
        fail(what + ": the palm projects outside the 3-D view")
    if share < 0.6:
        fail(what + ": only %.0f %% of the pixels around the palm's projection are the hand's" %
             (100 * share))


def check_object(probe, image, px, what):
    share = share_near(probe, image, px, probe["object"], 25, is_object)
    if share is None:
        fail(what + ": the object projects outside the 3-D view")
    if share < 0.2:
        fail(what + ": only %.0f %% of the pixels around the object's projection are the object's"
             % (100 * share))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fingerbench", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    chromium = os.environ.get("CHROMIUM") or shutil.which("chromium") or shutil.which(
        "chromium-browser")
    if not chromium:
        print("SKIP: chromium is not installed (Debian package chromium, scripts/install-deps.sh)")
        return SKIP
    try:
        import PIL  # noqa: F401
    except ImportError:
        print("SKIP: python3-pil is not installed (scripts/install-deps.sh)")
        return SKIP
    started = time.time()
    os.makedirs(args.out, exist_ok=True)

    def trial(name, *sets):
        folder = os.path.join(args.out, name)
        cmd = [args.fingerbench, "run", "--scenario", "paper-cylinder", "--out", folder,
               "--no-figure", "--view"]
        for s in sets:
            cmd += ["--set", s]
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode != 0:
            fail(" ".join(cmd) + " failed:\n" + run.stdout + run.stderr)
        return folder

    # A trial with contact.
    folder = trial("contact")
    header, frames = read_replay(os.path.join(folder, "replay.bin"))
    timeline = header["trial"]["timeline"]
    before = 0.1  # pre-shaping the spread, fingers open
    during = timeline["task_start_s"] + 0.5
    if pressed_tactels(header, frames, before) != 0:
        fail("the recorded trial already has pressure at %.2f s" % before)
    if pressed_tactels(header, frames, during) < 5:
        fail("the recorded trial has no contact at %.2f s: nothing to check" % during)
    page = os.path.join(folder, "replay.html")
    for label, t, want_pads in (("before-contact", before, False), ("during-task", during, True)):
        png = os.path.join(args.out, label + ".png")
        probe, console = render(chromium, page, t, png, os.path.join(args.out, label + ".log"))
        check_no_errors(probe, console, label)
        if abs(probe["time_s"] - t) > 1.0 / header["rate_hz"] + 1e-6:
            fail("%s: the page shows t = %.3f s, asked for %.3f s" % (label, probe["time_s"], t))
        image, px = load_pixels(png)
        check_hand(probe, image, px, label)
        check_object(probe, image, px, label)
        pad_pixels = count_pad_pixels(probe, image, px)
        print("    pad-coloured pixels: %d" % pad_pixels)
        if want_pads and pad_pixels < 30:
            fail("%s: %d pad-coloured pixels while %d tactels are pressed" %
                 (label, pad_pixels, pressed_tactels(header, frames, t)))
        if not want_pads and pad_pixels != 0:
            fail("%s: %d pad-coloured pixels before any contact" % (label, pad_pixels))

    # A trial without contact: the tin falls before the fingers close.
    folder = trial("no-contact", "table.enabled=false")
    header, frames = read_replay(os.path.join(folder, "replay.bin"))
    times = [frames[i * header["frame_size"]] for i in range(header["frame_count"])]
    if any(pressed_tactels(header, frames, t) for t in times):
        fail("the no-contact trial recorded pressure")
    page = os.path.join(folder, "replay.html")
    png = os.path.join(args.out, "no-contact.png")
    probe, console = render(chromium, page, times[-1], png, os.path.join(args.out, "no-contact.log"))
    check_no_errors(probe, console, "no-contact")
    image, px = load_pixels(png)
    check_hand(probe, image, px, "no-contact")
    pad_pixels = count_pad_pixels(probe, image, px)
    print("    pad-coloured pixels: %d" % pad_pixels)
    if pad_pixels != 0:
        fail("no-contact: %d pad-coloured pixels" % pad_pixels)
    print("PASS in %.1f s; screenshots in %s" % (time.time() - started, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
