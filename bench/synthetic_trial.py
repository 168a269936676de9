#!/usr/bin/env python3
"""A synthetic free-running trial from a manta time series (manta turn/zigzag/pullout --out DIR): the motion
channels with Gaussian measurement noise, the deflections and the propulsion command as recorded, and the
'# sigma:' line of the trial format (docs/identification.md).

usage: synthetic_trial.py IN.csv OUT.csv [--seed N] [--every K] [--channels a,b,...] [--sigma col=value,...]

Default noise (navigation grade): positions 0.2 m (depth 0.05 m), roll and pitch 0.05 deg, heading 0.1 deg,
velocities 0.01 m/s, rates 0.05 deg/s. --every K keeps every K-th sample.
"""
import argparse
import csv
import os
import random

NOISE = {"x0_m": 0.2, "y0_m": 0.2, "z0_m": 0.05, "phi_deg": 0.05, "theta_deg": 0.05, "psi_deg": 0.1,
         "u_m_s": 0.01, "v_m_s": 0.01, "w_m_s": 0.01, "p_deg_s": 0.05, "q_deg_s": 0.05, "r_deg_s": 0.05}
CONTROLS = ["dr_deg", "ds_deg", "db_deg", "uc_m_s"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--channels", default=",".join(NOISE))
    ap.add_argument("--sigma", default="")
    a = ap.parse_args()
    noise = dict(NOISE)
    for item in filter(None, a.sigma.split(",")):
        k, v = item.split("=")
        noise[k] = float(v)
    channels = [c for c in a.channels.split(",") if c]
    rng = random.Random(a.seed)
    with open(a.input, newline="") as f:
        rows = list(csv.DictReader(f))
    last = None
    lines = ["# synthetic trial from " + os.path.basename(a.input) + f" (seed {a.seed})",
             "# sigma: " + ", ".join(f"{c}={noise[c]:g}" for c in channels),
             ",".join(["t_s"] + channels + CONTROLS)]
    for i, r in enumerate(rows):
        if i % a.every:
            continue
        t = float(r["t_s"])
        if last is not None and t <= last:  # an event's repeated time
            continue
        last = t
        vals = [r["t_s"]] + [f"{float(r[c]) + rng.gauss(0.0, noise[c]):.6f}" for c in channels]
        lines.append(",".join(vals + [r[c] for c in CONTROLS]))
    tmp = a.output + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, a.output)


if __name__ == "__main__":
    main()
