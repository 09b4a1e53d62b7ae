#!/usr/bin/env python3
"""vrw report in a real browser (issue 13): Debian's chromium, headless.

    browser_report.py VRW ARTEFACT_DIR

Runs a small Cube-3 sweep (golden images, VCDs, a plot with a paper point, one failing point),
writes its report, then loads it in chromium twice: once inside a harness page whose script reads
the report's DOM (every <img> decoded with a non-zero natural size, the tables present) and once
for a screenshot, kept as ARTEFACT_DIR/sweep_report.png. Any console message from the report
(it has no script, so an error or an uncaught exception) fails the test. Exit 77 (skipped) without chromium.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

HARNESS = """<!DOCTYPE html><html><head><meta charset="utf-8"></head><body>
<iframe id="r" src="report.html" style="width:1200px;height:900px"></iframe><pre id="result">pending</pre>
<script>
document.getElementById("r").addEventListener("load", function () {
  var d = this.contentDocument, out = {};
  var imgs = Array.prototype.slice.call(d.images);
  out.images = imgs.length;
  out.broken = imgs.filter(function (i) { return !i.complete || i.naturalWidth === 0; })
                   .map(function (i) { return i.getAttribute("src"); });
  var q = function (s) { return d.querySelectorAll(s).length; };
  out.result_rows = q("#results tr") - 1;
  out.failed_rows = q("#results tr.failed");
  out.paper_tables = q("table.paper");
  out.paper_rows = q("table.paper tr") - q("table.paper");
  out.triples = q(".triple");
  out.models = q(".triple figure.model img");
  out.goldens = q(".triple figure.golden img");
  out.diffs = q(".triple figure.diff img");
  out.stats_tables = q("table.stats");
  out.vcd_links = q("a[href$='.vcd']");
  out.gtkw_links = q("a[href$='.gtkw']");
  out.plots = q(".plots img");
  out.title = d.title;
  document.getElementById("result").textContent = JSON.stringify(out);
});
</script></body></html>
"""


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(name)
        if p:
            return p
    return None


def browser(exe, args, log):
    # Root needs --no-sandbox; the logging flags put console messages on stderr.
    cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0",
           "--allow-file-access-from-files", "--virtual-time-budget=10000"] + args
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120, text=True)
    with open(log, "w") as f:
        f.write(r.stderr)
    # Headless chromium logs every console message as INFO:CONSOLE without its level; the report
    # has no script of its own, so any console message (an error, an uncaught exception) fails.
    bad = [l for l in r.stderr.splitlines() if ":CONSOLE" in l and "harness.html" not in l.rsplit("source:", 1)[-1]]
    bad += [l for l in r.stderr.splitlines() if "ERR_FILE_NOT_FOUND" in l]
    return r, bad


def main():
    vrw, artefacts = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    exe = chromium()
    if not exe:
        print("browser_report: chromium is not installed (apt-get install chromium): skipped")
        return 77
    os.makedirs(artefacts, exist_ok=True)
    t = tempfile.mkdtemp(prefix="vrw_browser_")
    spec = {"description": "browser test: Cube-3 bus width x clock, golden hybrid images, VCDs",
            "command": "cube3", "args": ["gen:ml:16"],
            "options": {"--size": "16x16", "--check": True, "--vcd": True},
            "axes": {"--bus-width": [4, 8], "--bus-mhz": [8, 12, 0]},
            "fields": {"frame_rate_hz": "/frame/frame_rate_hz", "bit_exact": "/golden_check/bit_exact"},
            "golden": {"command": "hybrid", "options": {"--bit-accurate": True}},
            "plots": [{"type": "line", "x": "bus-mhz", "y": "frame_rate_hz", "series": "bus-width",
                       "name": "fps", "paper_label": "a paper point"}],
            "paper": [[8, 1000]]}
    with open(os.path.join(t, "spec.json"), "w") as f:
        json.dump(spec, f)
    out = os.path.join(t, "out")
    for args in (["sweep", "spec.json", "--out", out, "--jobs", "2", "-q"], ["report", out]):
        r = subprocess.run([vrw] + args, cwd=t, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            print(f"browser_report: vrw {args[0]} failed: {r.stderr.strip()}")
            return 1
    with open(os.path.join(out, "harness.html"), "w") as f:
        f.write(HARNESS)
    failures = []
    r, bad = browser(exe, ["--dump-dom", "file://" + os.path.join(out, "harness.html")],
                     os.path.join(artefacts, "sweep_report_dom.log"))
    failures += ["console: " + l for l in bad]
    m = re.search(r'<pre id="result">(\{.*?\})</pre>', r.stdout, re.S)
    if not m:
        failures.append("the harness read no DOM (chromium exit %d)" % r.returncode)
        got = {}
    else:
        got = json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&"))
        print("browser_report: DOM", json.dumps(got))
    # 6 points: 4 that render (bus-mhz 0 is refused), each with model, golden, difference.
    want = {"result_rows": 6, "failed_rows": 2, "paper_tables": 1, "paper_rows": 1, "triples": 4, "models": 4,
            "goldens": 4, "diffs": 4, "stats_tables": 4, "vcd_links": 4, "gtkw_links": 4, "plots": 1,
            "broken": []}
    for k, v in want.items():
        if got.get(k) != v:
            failures.append(f"{k}: {got.get(k)!r}, expected {v!r}")
    if got and got.get("images", 0) < 4 * 4 + 1:  # triples + base planes + the plot
        failures.append(f"only {got.get('images')} images")
    shot = os.path.join(artefacts, "sweep_report.png")
    if os.path.exists(shot):
        os.remove(shot)
    r, bad = browser(exe, ["--screenshot=" + shot, "--window-size=1280,2400",
                           "file://" + os.path.join(out, "report.html")],
                     os.path.join(artefacts, "sweep_report_shot.log"))
    failures += ["console: " + l for l in bad]
    with open(shot, "rb") if os.path.exists(shot) else open(os.devnull, "rb") as f:
        head = f.read(8)
    if head != b"\x89PNG\r\n\x1a\n":
        failures.append("no screenshot written")
    if failures:
        print("browser_report: FAILED (outputs kept in %s)" % t)
        for x in failures:
            print("  " + x)
        return 1
    shutil.rmtree(t)
    print("browser_report: the report loads in chromium with no broken image or console error; screenshot "
          + shot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
