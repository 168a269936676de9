#!/usr/bin/env python3
"""Checks a manta report folder: report.json follows report/report.schema.json (and the renderer
reads no key the schema lacks), every figure listed in figures/manifest.json exists as a PNG that
decodes and is not blank and as an SVG that parses, shows data (plotted points > 0), and is
embedded in report.html; the expected figures are there; optionally a headless-Chromium
screenshot of the HTML is taken and must not be blank.

usage: check_report.py DIR EXPECTED_FIGURE[,...] [--screenshot FILE]
(every figure's SVG is checked too when the report was made with --svg)
"""
import json
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import jsonschema  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def fail(msg):
    print("check_report: FAIL: " + msg)
    sys.exit(1)


def not_blank(png):
    img = mpimg.imread(png)
    if img.ndim < 2 or img.shape[0] < 50 or img.shape[1] < 50:
        fail(f"{png}: {img.shape} is too small")
    if float(img[..., :3].std()) < 0.02:
        fail(f"{png}: blank (pixel standard deviation {img[..., :3].std():.4f})")
    return img.shape


def main():
    if len(sys.argv) < 3:
        fail(__doc__)
    folder, expected = sys.argv[1], [e for e in sys.argv[2].split(",") if e]
    want_svg = json.load(open(os.path.join(folder, "report.json"))).get("svg", False)
    schema = json.load(open(os.path.join(ROOT, "report", "report.schema.json")))
    jsonschema.Draft202012Validator.check_schema(schema)
    try:
        jsonschema.validate(json.load(open(os.path.join(folder, "report.json"))), schema,
                            cls=jsonschema.Draft202012Validator)
    except jsonschema.ValidationError as e:
        fail(f"report.json does not follow report/report.schema.json: {e.message} at {list(e.absolute_path)}")
    # Every key the renderer reads from the manifest is described by the schema.
    render = open(os.path.join(ROOT, "report", "render.py")).read()
    read = set(re.findall(r'rep(?:\.get\(|\[)"([a-z_0-9]+)"', render))
    if not read or read - set(schema["properties"]):
        fail(f"render.py reads manifest keys the schema lacks: {sorted(read - set(schema['properties']))}")
    print(f"  report.json follows the schema ({len(read)} keys read by the renderer)")
    manifest = json.load(open(os.path.join(folder, "figures", "manifest.json")))
    html = open(os.path.join(folder, "report.html")).read()
    for name in expected:
        if name not in manifest:
            fail(f"figure {name} missing (have {sorted(manifest)})")
    for name, entry in manifest.items():
        png = os.path.join(folder, "figures", entry["png"])
        shape = not_blank(png)
        if "svg" in entry:
            svg = os.path.join(folder, "figures", entry["svg"])
            root = ET.parse(svg).getroot()
            if not root.tag.endswith("svg"):
                fail(f"{svg}: not an SVG document")
        elif want_svg:
            fail(f"{name}: no SVG although the report was asked for one")
        if entry["points"] <= 0:
            fail(f"{name}: no data plotted")
        print(f"  {name}: {shape[1]}x{shape[0]} px, {entry['points']} points")
    if html.count("data:image/png;base64,") < len(manifest):
        fail("report.html does not embed every figure")
    for needle in ("G_h", "G_v", "tactical diameter", "Coefficients"):
        if needle not in html:
            fail(f"report.html lacks '{needle}'")
    if "--screenshot" in sys.argv:
        shot = sys.argv[sys.argv.index("--screenshot") + 1]
        browser = next((b for b in ("chromium", "chromium-browser", "google-chrome")
                        if subprocess.call(["sh", "-c", f"command -v {b} > /dev/null"]) == 0), None)
        if browser is None:
            fail("no headless Chromium (install Debian's chromium)")
        r = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                            "--window-size=1200,2400", f"--screenshot={os.path.abspath(shot)}",
                            "file://" + os.path.abspath(os.path.join(folder, "report.html"))],
                           capture_output=True, text=True, timeout=120)
        if r.returncode != 0 or not os.path.exists(shot):
            fail(f"chromium failed ({r.returncode}): {r.stderr[-500:]}")
        for line in r.stderr.splitlines():  # page errors (the report has no scripts; none expected)
            if "Uncaught" in line or "CONSOLE" in line and "error" in line.lower():
                fail("page error in Chromium: " + line)
        print(f"  screenshot {shot}: {not_blank(shot)[1]} px wide")
    print(f"check_report: {folder}: {len(manifest)} figures OK")


if __name__ == "__main__":
    main()
