#!/usr/bin/env python3
"""Adds the port-starboard mirror image of lateral captive runs to a captive CSV, for a vehicle that is
symmetric port-starboard (SUBOFF): the mirror of a run at rudder angle dr, drift angle beta or yaw-arm
radius R is the run at -dr, -beta, -R, with Y, K, N (and their primes) of opposite sign and X, Z, M
unchanged. The RANS deflection matrix runs the rudder at positive angles only
(data/matrices/openfoam_deflection_aff8.toml); this gives `manta fit` the symmetric sweep.

    python3 bench/mirror_lateral_runs.py IN.csv OUT.csv [--tests rudder,drift,arm_yaw]

Runs already present at the mirrored condition are not duplicated.
"""
import argparse
import csv

FLIP = {"rudder": "rudder_deg", "drift": "drift_deg", "arm_yaw": "arm_radius_m"}
LATERAL = ["Y_N", "K_Nm", "N_Nm", "Yp", "Kp", "Np"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("inp")
    ap.add_argument("out")
    ap.add_argument("--tests", default="rudder")
    a = ap.parse_args()
    tests = a.tests.split(",")
    with open(a.inp, newline="") as f:
        rows = list(csv.DictReader(f))
        fields = list(rows[0].keys())
    key = lambda r: tuple(r[k] for k in ("test", "speed_m_s", "drift_deg", "incidence_deg", "arm_radius_m",
                                          "rudder_deg", "stern_planes_deg", "bow_planes_deg"))
    present = {key(r) for r in rows}
    added = []
    for r in rows:
        if r["test"] not in tests or float(r[FLIP[r["test"]]]) == 0:
            continue
        m = dict(r)
        m[FLIP[r["test"]]] = repr(-float(r[FLIP[r["test"]]]))
        for k in LATERAL:
            m[k] = repr(-float(r[k]))
        if "campaign" in m:
            m["campaign"] = r["campaign"] + " (mirrored)"
        if key(m) not in present:
            added.append(m)
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows + added)
    print(f"{a.out}: {len(rows)} runs and {len(added)} mirror images")


if __name__ == "__main__":
    main()
