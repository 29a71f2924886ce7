#!/usr/bin/env python3
"""Checks a lobatto report.html the way a reader meets it: opened in headless Chromium.

usage: check_report.py CHROMIUM REPORT.html [--svg FILE ...] [--text TEXT ...]

- self-contained: no resource loaded from elsewhere (src=, <link>, url(), @import), no script;
- every --svg file occurs in the page byte for byte, one <figure> each;
- every --text occurs in the page (escaped text, e.g. "&lt;script&gt;");
- Chromium renders it: a copy of the page with a measuring script appended, loaded from another
  folder (so it cannot lean on files beside it), reports every inline SVG's size on the page and
  its drawing's bounding box (--dump-dom); a screenshot of the page itself at the full height has
  many colours, and so has the region of every figure (not blank, not one colour).
Prints one line per failure; exit 0 when there are none.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy
from PIL import Image

WIDTH = 1200
PROBE = """<script>
(function () {
  var figures = [];
  document.querySelectorAll('figure > svg').forEach(function (s) {
    var r = s.getBoundingClientRect(), b = s.getBBox();
    figures.push({x: r.left + scrollX, y: r.top + scrollY, w: r.width, h: r.height, bw: b.width, bh: b.height,
                  elements: s.querySelectorAll('path, text, use, rect, circle').length});
  });
  var pre = document.createElement('pre');
  pre.id = 'lobatto-probe';
  pre.textContent = JSON.stringify({height: document.documentElement.scrollHeight,
                                    tables: document.querySelectorAll('table').length, figures: figures});
  document.body.appendChild(pre);
})();
</script>
"""

failures = []


def fail(message):
    failures.append(message)
    print("FAIL " + message)


def chromium(binary, profile, *args):
    command = [binary, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--hide-scrollbars",
               "--force-device-scale-factor=1", "--disable-extensions", "--disable-background-networking",
               "--user-data-dir=" + profile, *args]
    r = subprocess.run(command, capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        fail(f"chromium exited {r.returncode}: {' '.join(command)}\n{r.stderr[-2000:]}")
    return r.stdout


def main(argv):
    binary, report = argv[0], argv[1]
    svgs, texts, mode = [], [], None
    for a in argv[2:]:
        if a in ("--svg", "--text"):
            mode = a
        elif mode == "--svg":
            svgs.append(a)
        elif mode == "--text":
            texts.append(a)
    page = open(report, "rb").read()
    html = page.decode("utf-8")

    # Self-contained.
    for pattern in (r"<link\b", r"<script\b", r"<img\b", r"<iframe\b", r"\bsrc\s*=", r"url\(\s*(?!['\"]?#)",
                    r"@import"):
        if re.search(pattern, html, re.IGNORECASE):
            fail(f"{report}: '{pattern}' found: the page would load something from elsewhere")
    # Figures byte for byte.
    for s in svgs:
        if open(s, "rb").read() not in page:
            fail(f"{report}: {s} is not in the page byte for byte")
    figures = html.count("<figure>")
    if figures != len(svgs):
        fail(f"{report}: {figures} figures, expected {len(svgs)} (the SVG files)")
    for t in texts:
        if t not in html:
            fail(f"{report}: lacks {t!r}")

    with tempfile.TemporaryDirectory() as tmp:
        # Measured in Chromium, from a copy elsewhere.
        probe = os.path.join(tmp, "probe.html")
        with open(probe, "w", encoding="utf-8") as f:
            f.write(html.replace("</body>", PROBE + "</body>"))
        dom = chromium(binary, os.path.join(tmp, "profile"), f"--window-size={WIDTH},1000",
                       "--virtual-time-budget=5000", "--dump-dom", "file://" + probe)
        m = re.search(r'<pre id="lobatto-probe">(.*?)</pre>', dom, re.S)
        if not m:
            fail(f"{report}: Chromium's DOM has no measurements (the page's script did not run)")
            return
        probe_result = json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&"))
        if len(probe_result["figures"]) != len(svgs):
            fail(f"{report}: Chromium sees {len(probe_result['figures'])} inline SVGs, expected {len(svgs)}")
        for k, fig in enumerate(probe_result["figures"]):
            if fig["w"] < 300 or fig["h"] < 150 or fig["bw"] < 200 or fig["bh"] < 100 or fig["elements"] < 20:
                fail(f"{report}: figure {k + 1} rendered empty or tiny: {fig}")
        if probe_result["tables"] < 1:
            fail(f"{report}: Chromium sees no table")

        # The page itself, whole, as a reader sees it.
        height = min(int(probe_result["height"]) + 10, 30000)
        shot = os.path.join(tmp, "shot.png")
        chromium(binary, os.path.join(tmp, "profile"), f"--window-size={WIDTH},{height}",
                 "--screenshot=" + shot, "file://" + os.path.abspath(report))
        if not os.path.exists(shot) or os.path.getsize(shot) < 1000:
            fail(f"{report}: no screenshot")
            return
        keep = os.environ.get("LOBATTO_REPORT_SHOT")  # to look at it: a path to copy it to
        if keep:
            import shutil
            shutil.copy(shot, keep)
        pixels = numpy.asarray(Image.open(shot).convert("RGB"))
        colours = len(numpy.unique(pixels.reshape(-1, 3), axis=0))
        if colours < 50:
            fail(f"{report}: the screenshot has {colours} colours: nothing much rendered")
        for k, fig in enumerate(probe_result["figures"]):
            x0, y0 = int(fig["x"]), int(fig["y"])
            region = pixels[y0:y0 + int(fig["h"]), x0:x0 + int(fig["w"])]
            if region.size == 0:
                fail(f"{report}: figure {k + 1} is outside the screenshot ({fig}, {pixels.shape})")
                continue
            flat = region.reshape(-1, 3)
            drawn = numpy.mean(numpy.any(flat < 235, axis=1))  # not white or near it
            n = len(numpy.unique(flat, axis=0))
            if n < 8 or drawn < 0.01:
                fail(f"{report}: figure {k + 1}'s region of the screenshot is blank ({n} colours, "
                     f"{100 * drawn:.2f}% drawn)")
        print(f"{report}: {len(svgs)} figures, {probe_result['tables']} tables, {colours} colours in a "
              f"{pixels.shape[1]}x{pixels.shape[0]} screenshot")


if __name__ == "__main__":
    main(sys.argv[1:])
    sys.exit(1 if failures else 0)
