#!/usr/bin/env python3
"""Linear coefficients from a captive-test matrix, side by side with a reference set.

    python3 scripts/panel_coefficients.py OUT/captive.csv [--added-mass OUT/added_mass.json]
        [--reference data/vehicles/suboff_roddy1990.json] [--markdown]

A first look at the panel solver's results until the Ceres fits of issue 5 exist: ordinary
least-squares slopes of the seed's linear-range data (method.md), in the prime system of the
run (the captive CSV's L and origin must be those of the reference set; the shipped
suboff_aff8.toml uses Roddy's L_BP = 4.261 m and origin 2.013 m aft of the nose):
  Y'v, N'v   drift tests, Y' = Y'v v' + Y'v|v| v'|v'| over -14..14 deg, v' = -sin(beta)
  Z'w, M'w   incidence tests, the same with w' = sin(alpha)
  Y'r, N'r   rotating arm in yaw, Y' = Y'r r' + Y'r|r| r'^2 through the origin, r' = L/R
  Z'q, M'q   rotating arm in pitch, the same with q' = L/R
  Y'dr, N'dr rudder tests, Y' = Y'dr d + Y'dr|dr| d|d| over -10..10 deg; Z'ds, M'ds the same
Added masses: X'udot = -m_uu / (rho/2 L^3) etc. from added_mass.json. Standard library only.
"""

import argparse
import csv
import json
import math
import sys


def slope(xs, ys, through_origin=False):
    if through_origin:
        return sum(x * y for x, y in zip(xs, ys)) / sum(x * x for x in xs)
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def two_term(xs, ys, g):
    """Least squares y = a x + b g(x) (no intercept); returns a."""
    s11 = sum(x * x for x in xs)
    s12 = sum(x * g(x) for x in xs)
    s22 = sum(g(x) ** 2 for x in xs)
    t1 = sum(x * y for x, y in zip(xs, ys))
    t2 = sum(g(x) * y for x, y in zip(xs, ys))
    return (t1 * s22 - t2 * s12) / (s11 * s22 - s12 * s12)


def linear_quadratic(xs, ys):
    return two_term(xs, ys, lambda x: x * x)


def odd_quadratic(xs, ys):
    return two_term(xs, ys, lambda x: x * abs(x))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("captive")
    ap.add_argument("--added-mass")
    ap.add_argument("--reference", default="data/vehicles/suboff_roddy1990.json")
    ap.add_argument("--length", type=float, default=4.261, help="L of the captive run [m] (for r' = L/R)")
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    # The batch appends; a condition run again (a resumed or repeated batch) counts once, last row.
    latest = {}
    for r in csv.DictReader(open(a.captive)):
        key = tuple(r[k] for k in ("test", "speed_m_s", "drift_deg", "incidence_deg", "arm_radius_m",
                                   "rudder_deg", "stern_planes_deg", "bow_planes_deg"))
        latest[key] = r
    rows = list(latest.values())
    if not rows:
        sys.exit(f"{a.captive}: no rows")
    deg = math.pi / 180

    def sel(test, pred):
        return [r for r in rows if r["test"] == test and pred(r)]

    out = {}
    # Static: Y' = Y'v v' + Y'v|v| v'|v'| over the whole +-14 deg sweep (the hull cross-flow
    # is odd and quadratic; a plain slope over a few degrees would absorb part of it).
    d = sel("drift", lambda r: True)
    x = [-math.sin(float(r["drift_deg"]) * deg) for r in d]
    out["Yv"] = odd_quadratic(x, [float(r["Yp"]) for r in d])
    out["Nv"] = odd_quadratic(x, [float(r["Np"]) for r in d])
    i = sel("incidence", lambda r: True)
    x = [math.sin(float(r["incidence_deg"]) * deg) for r in i]
    out["Zw"] = odd_quadratic(x, [float(r["Zp"]) for r in i])
    out["Mw"] = odd_quadratic(x, [float(r["Mp"]) for r in i])
    y = sel("arm_yaw", lambda r: True)
    x = [a.length / float(r["arm_radius_m"]) for r in y]
    out["Yr"] = linear_quadratic(x, [float(r["Yp"]) for r in y])
    out["Nr"] = linear_quadratic(x, [float(r["Np"]) for r in y])
    p = sel("arm_pitch", lambda r: True)
    x = [a.length / float(r["arm_radius_m"]) for r in p]
    out["Zq"] = linear_quadratic(x, [float(r["Zp"]) for r in p])
    out["Mq"] = linear_quadratic(x, [float(r["Mp"]) for r in p])
    # Controls: Y' = Y'dr dr + Y'dr|dr| dr|dr| over -10..10 deg (the appendage cross-flow is odd
    # and quadratic in the deflection, as the hull's is in drift).
    rd = sel("rudder", lambda r: True)
    x = [float(r["rudder_deg"]) * deg for r in rd]
    out["Ydr"] = odd_quadratic(x, [float(r["Yp"]) for r in rd])
    out["Ndr"] = odd_quadratic(x, [float(r["Np"]) for r in rd])
    sp = sel("stern_planes", lambda r: True)
    x = [float(r["stern_planes_deg"]) * deg for r in sp]
    out["Zds"] = odd_quadratic(x, [float(r["Zp"]) for r in sp])
    out["Mds"] = odd_quadratic(x, [float(r["Mp"]) for r in sp])
    if a.added_mass:
        P = json.load(open(a.added_mass))["prime"]
        for key, (i_, j_) in {"Xudot": "uu", "Yvdot": "vv", "Zwdot": "ww", "Mqdot": "qq", "Nrdot": "rr",
                              "Yrdot": "vr", "Nvdot": "rv", "Zqdot": "wq", "Mwdot": "qw"}.items():
            out[key] = -P[i_][j_]
    ref = json.load(open(a.reference))["coefficients"] if a.reference else {}
    sep = " | " if a.markdown else "  "
    head = ["coefficient", "manta (panel)", "reference", "difference"]
    if a.markdown:
        print("| " + " | ".join(head) + " |\n|---|---|---|---|")
    else:
        print(f"{head[0]:>12}  {head[1]:>14}  {head[2]:>12}  {head[3]:>10}")
    for k, v in out.items():
        r = ref.get(k, {}).get("value")
        diff = f"{100 * (v - r) / abs(r):+.0f} %" if r else "-"
        rs = f"{r:.6f}" if r is not None else "-"
        if a.markdown:
            print(f"| {k}' | {v:.6f} | {rs} | {diff} |")
        else:
            print(f"{k + chr(39):>12}  {v:14.6f}  {rs:>12}  {diff:>10}")


if __name__ == "__main__":
    main()
