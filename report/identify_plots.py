#!/usr/bin/env python3
"""Figures of a manta identify folder (manta identify --out DIR): for each trial, every measured channel with
the trial re-simulated by the starting and by the identified set (<trial>_channels.png) and the residuals
(simulated - measured) in noise standard deviations before and after (<trial>_residuals.png); the estimate's
correlation matrix (correlation.png). Reads identification.json and the trials' replay CSVs.

usage: identify_plots.py DIR
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ANGLES = {"phi_deg", "theta_deg", "psi_deg"}
LABELS = {
    "x0_m": "x0 [m]", "y0_m": "y0 [m]", "z0_m": "z0 [m]", "phi_deg": "roll φ [deg]", "theta_deg": "pitch θ [deg]",
    "psi_deg": "heading ψ [deg]", "u_m_s": "u [m/s]", "v_m_s": "v [m/s]", "w_m_s": "w [m/s]",
    "p_deg_s": "p [deg/s]", "q_deg_s": "q [deg/s]", "r_deg_s": "r [deg/s]",
}


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=100)
    plt.close(fig)
    os.replace(path + ".tmp.png", path)


def number(s):
    return float(s) if s not in ("", "nan") else math.nan


def wrap(d):
    return (d + 180.0) % 360.0 - 180.0


def grid(n):
    cols = 3 if n > 4 else 2 if n > 1 else 1
    return (n + cols - 1) // cols, cols


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: identify_plots.py DIR")
    folder = sys.argv[1]
    with open(os.path.join(folder, "identification.json")) as f:
        doc = json.load(f)

    for trial in doc["trials"]:
        stem = os.path.splitext(trial["replay"])[0]
        with open(os.path.join(folder, trial["replay"]), newline="") as f:
            rows = list(csv.DictReader(f))
        channels = list(trial["channels"].keys())
        t = [float(r["t_s"]) for r in rows]
        nr, nc = grid(len(channels))
        fig, axes = plt.subplots(nr, nc, figsize=(4.2 * nc, 2.6 * nr), squeeze=False)
        fig2, axes2 = plt.subplots(nr, nc, figsize=(4.2 * nc, 2.4 * nr), squeeze=False)
        for k, ch in enumerate(channels):
            ax, ax2 = axes[k // nc][k % nc], axes2[k // nc][k % nc]
            meas = [number(r[ch]) for r in rows]
            before = [number(r[ch + "_before"]) for r in rows]
            after = [number(r[ch + "_after"]) for r in rows]
            sigma = float(rows[0][ch + "_sigma"])
            if ch in ANGLES:  # unwrap the record onto the simulation's branch
                meas = [s + wrap(m - s) if not math.isnan(m) else m for m, s in zip(meas, after)]
            ax.plot(t, meas, ".", ms=1.5, color="0.55", label="measured")
            ax.plot(t, before, "--", lw=1.1, color="C3", label="start set")
            ax.plot(t, after, "-", lw=1.1, color="C0", label="identified")
            ax.set_ylabel(LABELS.get(ch, ch))
            ax.grid(alpha=0.3)
            rb = [(s - m) / sigma for s, m in zip(before, meas)]
            ra = [(s - m) / sigma for s, m in zip(after, meas)]
            ax2.plot(t, rb, lw=0.8, color="C3", label="start set")
            ax2.plot(t, ra, lw=0.8, color="C0", label="identified")
            ax2.axhline(2, color="0.4", lw=0.6, ls=":")
            ax2.axhline(-2, color="0.4", lw=0.6, ls=":")
            ax2.set_ylabel(ch + " / σ")
            ax2.set_yscale("symlog", linthresh=3)
            ax2.grid(alpha=0.3)
            if k // nc == nr - 1:
                ax.set_xlabel("t [s]")
                ax2.set_xlabel("t [s]")
        for k in range(len(channels), nr * nc):
            axes[k // nc][k % nc].axis("off")
            axes2[k // nc][k % nc].axis("off")
        axes[0][0].legend(fontsize=7, loc="best")
        axes2[0][0].legend(fontsize=7, loc="best")
        name = os.path.basename(trial["file"])
        fig.suptitle(f"{name}: measured and re-simulated", fontsize=10)
        fig2.suptitle(f"{name}: residuals (simulated − measured) in noise σ (±2σ dotted; symlog beyond 3)",
                      fontsize=10)
        save(fig, os.path.join(folder, stem + "_channels.png"))
        save(fig2, os.path.join(folder, stem + "_residuals.png"))

    keys = [c["key"] for c in doc["coefficients"]]
    with open(os.path.join(folder, "correlation.csv"), newline="") as f:
        corr = [[float(x) for x in row[1:]] for row in list(csv.reader(f))[1:]]
    with open(os.path.join(folder, "data_correlation.csv"), newline="") as f:
        dcorr = [[float(x) for x in row[1:]] for row in list(csv.reader(f))[1:]]
    n = len(keys)
    fig, axes = plt.subplots(1, 2, figsize=(2.2 + 0.9 * n * 2, 1.6 + 0.8 * n), squeeze=False)
    for ax, m, title in ((axes[0][0], corr, "estimate (priors included)"), (axes[0][1], dcorr, "trials alone")):
        im = ax.imshow(m, vmin=-1, vmax=1, cmap="RdBu_r")
        ax.set_xticks(range(n))
        ax.set_yticks(range(n))
        ax.set_xticklabels(keys, rotation=60, fontsize=8)
        ax.set_yticklabels(keys, fontsize=8)
        for i in range(n):
            for j in range(n):
                ax.text(j, i, f"{m[i][j]:.2f}", ha="center", va="center", fontsize=6.5,
                        color="white" if abs(m[i][j]) > 0.6 else "black")
        ax.set_title("correlation: " + title, fontsize=9)
    fig.colorbar(im, ax=axes[0].tolist(), shrink=0.8)
    fig.savefig(os.path.join(folder, "correlation.tmp.png"), dpi=100, bbox_inches="tight")
    plt.close(fig)
    os.replace(os.path.join(folder, "correlation.tmp.png"), os.path.join(folder, "correlation.png"))


if __name__ == "__main__":
    main()
