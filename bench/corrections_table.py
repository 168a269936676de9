#!/usr/bin/env python3
"""The embedded solver's linear coefficients with potential flow only, with each viscous correction
added on its own, and with all of them (docs/panel_method.md, "Corrections, one at a time").

    python3 bench/corrections_table.py VEHICLE.toml [--panels 4000] [--manta build/app/manta]
                                       [--work DIR] [--csv OUT.csv]

Each column is one `manta captive` campaign on the embedded default matrix with the other
corrections switched off (--without), fitted by `manta fit` against the vehicle file's
[simulation] reference_set when it has one. Prints a Markdown table.
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import tempfile

CORRECTIONS = ["friction", "hull-crossflow", "appendage-crossflow", "hull-lift", "boundary-layer", "tail-wake",
               "tail-vortex", "section-lift", "junction-drag"]
LINEAR = ["Yv", "Nv", "Zw", "Mw", "Yr", "Nr", "Zq", "Mq", "Ydr", "Ndr", "Zds", "Mds", "Kv", "Kdr", "Xuu"]
COLUMNS = [("potential", []), ("+ hull lift", ["hull-lift"]), ("+ boundary layer", ["boundary-layer"]),
           ("+ tail wake", ["tail-wake"]), ("+ hull lift + tail vortex", ["hull-lift", "tail-vortex"]), ("+ section lift", ["section-lift"]), ("+ cross-flow drag", ["hull-crossflow", "appendage-crossflow"]),
           ("+ friction", ["friction", "junction-drag"]), ("all", CORRECTIONS)]
# For a vehicle with a ring wing: all corrections with the ring non-lifting (--without ring-lift), the
# model before the ring's Kutta condition. The ring lifts in every other column.
RING_COLUMN = ("all, ring non-lifting", CORRECTIONS)


def has_ring(vehicle):
    return re.search(r'(AFF-[67]|Roddy-1|^\s*\[\[ring_wing\]\])', open(vehicle).read(), re.M) is not None


def reference_of(vehicle):
    text = open(vehicle).read()
    m = re.search(r'^\s*reference_set\s*=\s*"([^"]+)"', text, re.M)
    return os.path.join(os.path.dirname(os.path.abspath(vehicle)), m.group(1)) if m else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("vehicle")
    ap.add_argument("--panels", type=int, default=4000)
    ap.add_argument("--manta", default=os.path.join(os.path.dirname(__file__), "..", "build", "app", "manta"))
    ap.add_argument("--work", default=None)
    ap.add_argument("--csv", default=None)
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="manta_corrections_")
    ref = reference_of(a.vehicle)
    length = None
    values, reference = {}, {}
    columns = COLUMNS + ([RING_COLUMN] if has_ring(a.vehicle) else [])
    for name, added in columns:
        without = [c for c in CORRECTIONS if c not in added] + (["ring-lift"] if name == RING_COLUMN[0] else [])
        out = os.path.join(work, re.sub(r"[^a-z]+", "_", name).strip("_"))
        cmd = [a.manta, "captive", a.vehicle, "--panels", str(a.panels), "--out", out]
        if without:
            cmd += ["--without", ",".join(without)]
        if os.path.exists(os.path.join(out, "captive.csv")):
            os.remove(os.path.join(out, "captive.csv"))
        head = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        if length is None:
            length = float(re.search(r"L = ([0-9.eE+-]+) m", head).group(1))
        fit = [a.manta, "fit", os.path.join(out, "captive.csv"), "--length", str(length)]
        if ref:
            fit += ["--reference", ref]
        text = subprocess.run(fit, check=True, capture_output=True, text=True).stdout
        values[name] = {}
        for line in text.splitlines():
            t = line.split()
            if t and t[0] in LINEAR:
                values[name][t[0]] = float(t[1])
                if ref and len(t) >= 3 and t[-1] == "%":
                    reference[t[0]] = float(t[-3])
        print(f"  {name}: done", file=sys.stderr)
    names = [n for n, _ in columns]
    header = "| coefficient | " + " | ".join(names) + (" | reference |" if ref else " |")
    print(header)
    print("|" + "---|" * (len(names) + 1 + (1 if ref else 0)))
    for c in LINEAR:
        row = [f"{values[n].get(c, float('nan')):.5f}" for n in names]
        line = f"| {c}′ | " + " | ".join(row)
        if ref:
            line += f" | {reference[c]:.5f}" if c in reference else " | –"
        print(line + " |")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["coefficient"] + names + (["reference"] if ref else []))
            for c in LINEAR:
                w.writerow([c] + [values[n].get(c, "") for n in names] + ([reference.get(c, "")] if ref else []))


if __name__ == "__main__":
    main()
