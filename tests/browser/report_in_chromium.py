#!/usr/bin/python3
"""The sweep report as a researcher sees it: report.html of a small sweep (fake trials with
stored series, so no physics runs) rendered in headless Chromium at 1400 and 800 px. Checks
that every image loads, that nothing but a table's own scroll box is wider than the window,
that no table cell wraps over three lines, that every figure comes before the first table,
and that no Markdown mark shows literally.

usage: report_in_chromium.py --fingerbench BUILD/bench/fingerbench --work DIR
Exit 0 when every check passes, 1 naming each failure, 77 (ctest's skip) without chromium.
"""
import argparse
import html
import json
import os
import re
import shutil
import subprocess
import sys

SKIP = 77
WIDTHS = (1400, 800)

SWEEP = """name: browser-check
scenario: default
seed: 7
seeds: 2
record_series: true
axes:
  - zip:
      object: [tin, soda-can]
      hand.presentation: [side, side]
  - grid:
      planner.bias_counts: [0, -80]
  - zip:
      path.translate_m: [[0, -0.002, 0], [0, -0.004, 0]]
      path.steps: [60, 120]
  - grid:
      policy: [open-loop, paper]
"""

# Runs on the report's load event (every image loaded or failed) and sends its findings to the
# page that framed it.
PROBE = """<script>
window.addEventListener('load', () => {
  const width = document.documentElement.clientWidth;
  const problems = [];
  const scrollBoxes = [...document.querySelectorAll('.table-scroll')];
  const inBox = (e) => scrollBoxes.some((b) => b !== e && b.contains(e));
  for (const img of document.images) {
    if (!img.complete || img.naturalWidth === 0)
      problems.push('image does not load: ' + img.getAttribute('src'));
  }
  if (document.documentElement.scrollWidth > width)
    problems.push('the page is ' + document.documentElement.scrollWidth + ' px wide');
  for (const e of document.body.querySelectorAll('*')) {
    if (inBox(e)) continue;
    const r = e.getBoundingClientRect();
    if (r.width > 0 && (r.right > width + 0.5 || r.left < -0.5))
      problems.push(e.tagName.toLowerCase() + ' "' + e.textContent.slice(0, 40) +
                    '" spans ' + Math.round(r.left) + '..' + Math.round(r.right) + ' px');
  }
  for (const table of document.querySelectorAll('table')) {
    if (!table.parentElement.classList.contains('table-scroll'))
      problems.push('a table outside a scroll box: ' + table.textContent.slice(0, 40));
  }
  for (const cell of document.querySelectorAll('td, th')) {
    // The cell's own text (a row is as tall as its tallest cell).
    const range = document.createRange();
    range.selectNodeContents(cell);
    const lines = range.getBoundingClientRect().height / parseFloat(getComputedStyle(cell).lineHeight);
    if (lines > 3.05)
      problems.push('cell "' + cell.textContent + '" wraps over ' + lines.toFixed(1) + ' lines');
  }
  const firstTable = document.querySelector('table');
  const images = [...document.images].filter((i) => i.getAttribute('src').startsWith('plots/'));
  for (const img of images) {
    if (firstTable && img.compareDocumentPosition(firstTable) !== Node.DOCUMENT_POSITION_FOLLOWING)
      problems.push('plot after the first table: ' + img.getAttribute('src'));
  }
  const text = document.body.innerText;
  if (text.includes('`')) problems.push('a literal backtick in the text');
  if (text.includes('**')) problems.push('a literal ** in the text');
  window.parent.postMessage({width, images: document.images.length, plots: images.length,
                             problems}, '*');
});
</script>
"""

# The report framed once per width (one browser start for all), the findings written into the
# DOM as JSON, where --dump-dom shows them.
FRAMES = """<!DOCTYPE html>
<html><body>
%s
<script>
const results = [];
window.addEventListener('message', (e) => {
  results.push(e.data);
  if (results.length === %d) {
    const out = document.createElement('pre');
    out.id = 'probe-result';
    out.textContent = JSON.stringify(results);
    document.body.appendChild(out);
  }
});
</script>
</body></html>
"""
FRAME = '<iframe src="report.probe.html" width="%d" height="1000"></iframe>'



def chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


def render(browser, page):
    """The probe's findings for each frame of `page`."""
    # The virtual time budget lets the frames' messages arrive before the DOM is dumped.
    command = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               "--no-first-run", "--virtual-time-budget=10000", "--window-size=2400,1200",
               "--dump-dom", "file://" + page]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    found = re.search(r'<pre id="probe-result">(.*?)</pre>', done.stdout, re.S)
    if not found:
        raise RuntimeError("chromium (exit %d) gave no probe result; stderr: %s" %
                           (done.returncode, done.stderr[-2000:]))
    return json.loads(html.unescape(found.group(1)))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--fingerbench", required=True)
    parser.add_argument("--work", required=True, help="a scratch folder (emptied first)")
    args = parser.parse_args(argv)
    browser = chromium()
    if browser is None:
        print("SKIP: chromium is not installed (scripts/install-deps.sh installs the Debian "
              "package chromium); the report was not checked in a browser")
        return SKIP
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    sweep = os.path.join(args.work, "browser.yaml")
    with open(sweep, "w") as f:
        f.write(SWEEP)
    report = os.path.join(args.work, "report")
    subprocess.run([args.fingerbench, "sweep", sweep, "--fake-trials", "--jobs", "2", "--out",
                    os.path.join(args.work, "r.sqlite"), "--report", report], check=True)
    with open(os.path.join(report, "report.html")) as f:
        page = f.read()
    if "</body>" not in page:
        print("FAIL: report.html has no </body>")
        return 1
    # A copy beside the report (its images' paths stay valid) with the probe added, and the page
    # that frames it at each width.
    with open(os.path.join(report, "report.probe.html"), "w") as f:
        f.write(page.replace("</body>", PROBE + "</body>"))
    frames = os.path.join(report, "probe-frames.html")
    with open(frames, "w") as f:
        f.write(FRAMES % ("\n".join(FRAME % w for w in WIDTHS), len(WIDTHS)))
    results = render(browser, os.path.abspath(frames))
    failures = 0
    if sorted(r["width"] for r in results) != sorted(WIDTHS):
        print("FAIL: the frames report widths %s, not %s" % ([r["width"] for r in results],
                                                             list(WIDTHS)))
        failures += 1
    for result in sorted(results, key=lambda r: -r["width"]):
        width = result["width"]
        print("%d px: %d images (%d plots), %d problems" %
              (width, result["images"], result["plots"], len(result["problems"])))
        for p in result["problems"]:
            print("FAIL at %d px: %s" % (width, p))
        failures += len(result["problems"])
        if result["plots"] < 3:
            print("FAIL at %d px: only %d plots in the report" % (width, result["plots"]))
            failures += 1
        if result["images"] <= result["plots"]:
            print("FAIL at %d px: no Figure-6 image in the report" % width)
            failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
