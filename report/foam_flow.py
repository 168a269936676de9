#!/usr/bin/env python3
"""The flow picture of one OpenFOAM captive run (issue 18): surface pressure on the vehicle and the wake
behind its stern, headless, from OpenFOAM's own sampling and matplotlib (no ParaView needed).

    /usr/bin/python3 report/foam_flow.py CASE_DIR --out FIGURE.png [--speed U]

CASE_DIR is a finished manta OpenFOAM case (its Allrun ran; a decomposed case is reconstructed first).
The script writes system/mantaFlowSurfaces, runs `postProcess -func` on the latest time to sample
  - the kinematic pressure on every vehicle patch (raw format: x y z p), and
  - the velocity on a cross-plane 0.1 L behind the tail (x y z Ux Uy Uz),
and draws three panels: the pressure coefficient C_p = p / (U²/2) on the starboard and port halves seen
from the side (x forward to the left, z down), and the wake plane: axial velocity u/U with the
cross-flow (v, w) as arrows, in body axes about the moment origin (x forward, y starboard, z down).
"""
import argparse
import glob
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy  # noqa: E402

SURFACES = """FoamFile {{ version 2.0; format ascii; class dictionary; object mantaFlowSurfaces; }}
functions
{{
mantaFlowSurfaces
{{
    type            surfaces;
    libs            ("libsampling.so");
    writeControl    timeStep;
    writeInterval   1;
    surfaceFormat   raw;
    interpolationScheme cellPoint;
    fields          (p {velocity});
    surfaces
    (
        vehicle {{ type patch; patches ("vehicle.*"); interpolate false; }}
        wake {{ type cuttingPlane; planeType pointAndNormal;
               pointAndNormalDict {{ point ({x:.6g} 0 0); normal (1 0 0); }} interpolate true; }}
    );
}}
}}
"""


def fail(msg):
    print(f"foam_flow.py: {msg}", file=sys.stderr)
    sys.exit(1)


def run(cmd, case):
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    with open(os.path.join(case, "log.manta_flow"), "a") as log:
        r = subprocess.run(cmd, cwd=case, stdout=log, stderr=subprocess.STDOUT, env=env)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} failed in {case} (see log.manta_flow)")


def read_raw(path):
    rows = [list(map(float, line.split())) for line in open(path) if line.strip() and not line.startswith("#")]
    if not rows:
        fail(f"{path}: no samples")
    return numpy.array(rows)


def latest(case):
    times = [d for d in os.listdir(case) if d.replace(".", "", 1).isdigit() and d != "0"]
    if not times:
        fail(f"{case}: no time folder written (the run has not finished)")
    return max(times, key=float)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case")
    ap.add_argument("--out", required=True)
    ap.add_argument("--speed", type=float, default=None, help="onset speed [m/s] (default: from 0/U)")
    a = ap.parse_args()
    case = os.path.abspath(a.case)
    if not os.path.exists(os.path.join(case, ".manta_done")):
        fail(f"{case}: not a finished manta case (no .manta_done)")
    if glob.glob(os.path.join(case, "processor*")) and not [d for d in os.listdir(case) if d not in ("0",) and
                                                            d.replace(".", "", 1).isdigit()]:
        run(["reconstructPar", "-latestTime"], case)
    velocity = "Urel" if os.path.exists(os.path.join(case, "constant", "SRFProperties")) else "U"
    # The vehicle's extent from the mesh's own patch points: sample once to find the tail.
    pts = os.path.join(case, "constant", "polyMesh", "points")
    if not os.path.exists(pts):
        fail(f"{case}: no constant/polyMesh/points")
    t = latest(case)
    text = open(os.path.join(case, "manta_condition.txt")).read().splitlines()
    cond = dict(zip(text[0].split(","), text[1].split(",")))
    U = a.speed or float(cond["speed_m_s"])
    # First pass on the vehicle patch alone gives the tail position for the wake plane.
    with open(os.path.join(case, "system", "mantaFlowSurfaces"), "w") as f:
        f.write(SURFACES.format(velocity=velocity, x=0.0))
    run(["postProcess", "-dict", "system/mantaFlowSurfaces", "-fields", f"(p {velocity})", "-time", t], case)
    root = os.path.join(case, "postProcessing", "mantaFlowSurfaces", t)
    p_file = glob.glob(os.path.join(root, "p_vehicle.raw")) or glob.glob(os.path.join(root, "*", "p_vehicle.raw"))
    if not p_file:
        fail(f"{root}: no p_vehicle.raw")
    P = read_raw(p_file[0])
    L = P[:, 0].max() - P[:, 0].min()
    x_tail = P[:, 0].min()
    with open(os.path.join(case, "system", "mantaFlowSurfaces"), "w") as f:
        f.write(SURFACES.format(velocity=velocity, x=x_tail - 0.1 * L))
    run(["postProcess", "-dict", "system/mantaFlowSurfaces", "-fields", f"(p {velocity})", "-time", t], case)
    w_file = glob.glob(os.path.join(root, f"{velocity}_wake.raw")) or \
        glob.glob(os.path.join(root, "*", f"{velocity}_wake.raw"))
    if not w_file:
        fail(f"{root}: no {velocity}_wake.raw")
    W = read_raw(w_file[0])
    Cp = P[:, 3] / (0.5 * U * U)
    fig = plt.figure(figsize=(12, 10))
    grid = fig.add_gridspec(3, 2, height_ratios=[1, 1, 1.6])
    lim = numpy.percentile(numpy.abs(Cp), 99)
    for k, (side, sel, title) in enumerate(((1, P[:, 1] >= 0, "starboard side"), (-1, P[:, 1] < 0, "port side"))):
        ax = fig.add_subplot(grid[k, :])
        order = numpy.argsort(side * P[sel, 1])  # the near side drawn last
        size = max(1.0, 8000.0 / max(1, int(sel.sum())))  # about filled at any face count
        sc = ax.scatter(P[sel, 0][order], P[sel, 2][order], c=Cp[sel][order], s=size, cmap="RdBu_r",
                        vmin=-lim, vmax=lim, linewidths=0)
        ax.set_aspect("equal")
        ax.invert_xaxis()
        ax.invert_yaxis()  # z down
        ax.set_title(f"C_p = p / (U²/2), {title}", fontsize=10)
        ax.set_xlabel("x [m] (forward, from the moment origin)")
        ax.set_ylabel("z [m] (down)")
        fig.colorbar(sc, ax=ax, shrink=0.9, label="C_p", pad=0.01)
    # The water's axial speed past the body (the onset is along −x in body axes): 1 outside the wake;
    # and the cross-flow relative to the onset's, which shows the vortices.
    y, z, ux = W[:, 1], W[:, 2], -W[:, 3] / U
    R = 1.5 * max(numpy.abs(P[:, 1]).max(), numpy.abs(P[:, 2]).max())  # the vehicle's span and a half
    keep = (numpy.abs(y) < R) & (numpy.abs(z) < R)
    if keep.sum() < 10:
        fail("wake plane: too few samples near the axis")
    far = ~keep if (~keep).sum() > 0 else keep
    v0, w0 = numpy.median(W[far, 4]), numpy.median(W[far, 5])
    dv, dw = (W[:, 4] - v0) / U, (W[:, 5] - w0) / U
    x_plane = x_tail - 0.1 * L
    step = max(1, int(keep.sum() / 500))
    idx = numpy.nonzero(keep)[0][::step]
    for col, (values, label, cmap) in enumerate(((ux[keep], "axial water speed / U", "viridis"),
                                                 (numpy.hypot(dv, dw)[keep], "|cross-flow − onset's| / U", "magma"))):
        ax = fig.add_subplot(grid[2, col])
        tc = ax.tricontourf(y[keep], z[keep], values, levels=20, cmap=cmap)
        fig.colorbar(tc, ax=ax, shrink=0.9, label=label)
        if col == 1:
            ax.quiver(y[idx], z[idx], dv[idx], dw[idx], color="white", scale=1.0, width=0.004)
        ax.set_aspect("equal")
        ax.invert_yaxis()
        ax.set_xlabel("y [m] (starboard)")
        ax.set_ylabel("z [m] (down)")
        ax.set_title(f"wake at x = {x_plane:.3g} m (0.1 L behind the tail)" if col == 0 else
                     "cross-flow less the onset's (arrows)", fontsize=10)
    drift = float(cond.get("drift_deg", 0) or 0)
    fig.suptitle(f"{os.path.basename(case)}: OpenFOAM, time {t}, U = {U:g} m/s, drift {drift:g}°")
    fig.tight_layout()
    fig.savefig(a.out, dpi=100)
    print(f"foam_flow.py: wrote {a.out} ({len(P)} surface samples, {len(W)} wake samples)")


if __name__ == "__main__":
    main()
