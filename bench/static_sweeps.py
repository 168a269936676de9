#!/usr/bin/python3
"""Side force and yaw moment against drift, normal force and pitch moment against incidence, to ±18°,
for one or more vehicle files, with the embedded solver's corrections on (solid) and potential flow
only (dashed). Writes one PNG and the CSV of the curves.

    python3 bench/static_sweeps.py OUT.png VEHICLE.toml [VEHICLE.toml ...] [--panels 4000]
"""
import argparse
import csv
import os
import subprocess
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
POTENTIAL = "friction,hull-crossflow,appendage-crossflow,hull-lift,boundary-layer,tail-wake,section-lift"


def sweep(manta, vehicle, panels, without, out):
    cmd = [manta, "captive", vehicle, "--panels", str(panels), "--matrix",
           os.path.join(HERE, "..", "data", "matrices", "static_18.toml"), "--out", out]
    if without:
        cmd += ["--without", without]
    if os.path.exists(os.path.join(out, "captive.csv")):
        os.remove(os.path.join(out, "captive.csv"))
    subprocess.run(cmd, check=True, capture_output=True)
    return list(csv.DictReader(open(os.path.join(out, "captive.csv"))))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("png")
    ap.add_argument("vehicles", nargs="+")
    ap.add_argument("--panels", type=int, default=4000)
    ap.add_argument("--manta", default=os.path.join(HERE, "..", "build", "app", "manta"))
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="manta_static_")
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    colours = ["#1f618d", "#c0392b", "#27ae60", "#8e44ad"]
    table = []
    for i, v in enumerate(a.vehicles):
        name = os.path.splitext(os.path.basename(v))[0]
        for style, without in (("-", ""), ("--", POTENTIAL)):
            rows = sweep(a.manta, v, a.panels, without, os.path.join(work, f"{name}_{'pot' if without else 'all'}"))
            label = f"{name}, {'potential flow only' if without else 'all corrections'}"
            for test, angle, loads, row in (("drift", "drift_deg", ("Yp", "Np"), 0),
                                            ("incidence", "incidence_deg", ("Zp", "Mp"), 1)):
                data = sorted((float(r[angle]), r) for r in rows if r["test"] == test)
                x = [d for d, _ in data]
                for j, load in enumerate(loads):
                    y = [float(r[load]) for _, r in data]
                    axes[row][j].plot(x, y, style, marker="o" if not without else None, ms=3,
                                      color=colours[i % len(colours)], label=label)
                    for xv, yv in zip(x, y):
                        table.append([name, "potential" if without else "all", test, xv, load, yv])
    labels = [("β [deg]", "Y′ (prime)", "side force in drift"), ("β [deg]", "N′ (prime)", "yaw moment in drift"),
              ("α [deg]", "Z′ (prime)", "normal force in incidence"), ("α [deg]", "M′ (prime)", "pitch moment in incidence")]
    for ax, (xl, yl, title) in zip(axes.flat, labels):
        ax.axhline(0, color="#999999", lw=0.6)
        ax.axvline(0, color="#999999", lw=0.6)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle("Static loads, embedded panel solver (v′ = −sin β, w′ = sin α; body axes about the moment origin)")
    fig.tight_layout()
    fig.savefig(a.png, dpi=110)
    with open(os.path.splitext(a.png)[0] + ".csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["vehicle", "corrections", "test", "angle_deg", "load", "value_prime"])
        w.writerows(table)
    print(a.png)


if __name__ == "__main__":
    main()
