#!/usr/bin/env python3
"""A coefficient set whose every free-text field carries markup (a <script> vehicle name, an
onerror attribute in the length name, an SVG onload in a source) is reported; the page must show
the text and contain no script element and no event-handler attribute.

usage: check_hostile_report.py MANTA SET.json WORK_DIR
"""
import json
import os
import re
import subprocess
import sys


def main():
    manta, set_file, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    s = json.load(open(set_file))
    s["vehicle"]["name"] = "<script>alert('name')</script>"
    s["vehicle"]["configuration"] = "<img src=x onerror=alert('configuration')>"
    s["reference"]["length_name"] = "\"><img src=x onerror=alert('length')>"
    first = next(iter(s["coefficients"]))
    s["coefficients"][first]["source"] = "<svg onload=alert('source')>"
    hostile = os.path.join(work, "hostile.json")
    json.dump(s, open(hostile, "w"), indent=1)
    out = os.path.join(work, "report")
    r = subprocess.run([manta, "report", hostile, "--out", out, "--rudders", "20"], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"manta report failed ({r.returncode}): {r.stderr[-800:]}")
    page = open(os.path.join(out, "report.html")).read()
    if re.search(r"<\s*script", page, re.I):
        sys.exit("report.html has a script element")
    handler = re.search(r"<[^>]*\son[a-z]+\s*=", page, re.I)
    if handler:
        sys.exit(f"report.html has an event-handler attribute: {handler.group(0)[:80]}")
    if "&lt;script&gt;" not in page:
        sys.exit("report.html does not show the vehicle name as text")
    print("check_hostile_report: no script, no handler attribute; the names shown as text")


if __name__ == "__main__":
    main()
