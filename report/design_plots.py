#!/usr/bin/env python3
"""Figures of a manta design folder (manta design --out DIR): the convergence history, the sweeps of the
governing quantities through the optimum, and the trade-off between the objective and the most binding
requirement. Reads history.csv, sweep.csv, tradeoff.csv and summary.json; writes history.png, sweep.png and
tradeoff.png next to them.

usage: design_plots.py DIR
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import outlines as outlines_module  # noqa: E402


def read_csv(path):
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=110)
    plt.close(fig)
    os.replace(path + ".tmp.png", path)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: design_plots.py DIR")
    folder = sys.argv[1]
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    params = [p["name"] for p in summary["parameters"]]
    reqs = summary["requirements"]
    labels = [r["requirement"] for r in reqs]
    objective = summary["objective"]["quantity"]
    if summary["objective"]["kind"] == "maximize_margin":
        objective = "margin of " + objective

    hist = read_csv(os.path.join(folder, "history.csv"))
    if hist:
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
        n = [int(r["evaluation"]) for r in hist]
        axes[0].plot(n, [float(r["objective"]) for r in hist], "o-", ms=3)
        axes[0].set_xlabel("pipeline evaluation")
        axes[0].set_ylabel(objective)
        axes[0].set_title("objective")
        viol = [max(float(r["max_violation"]), 1e-12) for r in hist]
        axes[1].semilogy(n, viol, "o-", ms=3, color="C3")
        axes[1].set_xlabel("pipeline evaluation")
        axes[1].set_ylabel("worst relative violation")
        axes[1].set_title("requirements (1e-12: all met)")
        for ax in axes:
            ax.grid(alpha=0.3)
        save(fig, os.path.join(folder, "history.png"))

    sweep = read_csv(os.path.join(folder, "sweep.csv"))
    if sweep:
        opt = {p["name"]: p["optimum"] for p in summary["parameters"]}
        rows = len(labels) + 1
        fig, axes = plt.subplots(rows, len(params), figsize=(max(6.5, 4.2 * len(params)), 2.2 * rows), squeeze=False)
        for j, p in enumerate(params):
            pts = [r for r in sweep if r["parameter"] == p]
            xs = [float(r[p]) for r in pts]
            for i, lbl in enumerate(labels + ["objective"]):
                ax = axes[i][j]
                ys = [float(r[lbl]) for r in pts]
                ax.plot(xs, ys, "o-", ms=3)
                ax.axvline(opt[p], color="k", lw=0.8, ls="--")
                if i < len(labels):
                    text = lbl  # the bound as the requirement states it
                    for op in ("≥", "≤"):
                        if op in text:
                            try:
                                ax.axhline(float(text.split(op)[1]), color="C3", lw=0.8)
                            except ValueError:
                                pass
                    ax.set_ylabel(lbl.split(" ≥")[0].split(" ≤")[0], fontsize=8)
                else:
                    ax.set_ylabel(objective, fontsize=8)
                ax.grid(alpha=0.3)
                if i == rows - 1:
                    ax.set_xlabel(p)
        fig.suptitle("Governing quantities through the optimum (dashed: optimum; red: bound)", fontsize=10)
        save(fig, os.path.join(folder, "sweep.png"))

    trade = read_csv(os.path.join(folder, "tradeoff.csv"))
    if trade:
        fig, ax = plt.subplots(figsize=(6, 4))
        b = [float(r["bound"]) for r in trade]
        f = [float(r["objective"]) for r in trade]
        ok = [r["feasible"] == "1" for r in trade]
        ax.plot(b, f, "-", color="C0")
        ax.plot([x for x, k in zip(b, ok) if k], [y for y, k in zip(f, ok) if k], "o", color="C0", label="feasible")
        if not all(ok):
            ax.plot([x for x, k in zip(b, ok) if not k], [y for y, k in zip(f, ok) if not k], "x", color="C3",
                    label="infeasible")
        binding = [r for r in reqs if r["active"]]
        ax.set_xlabel("bound of " + (binding[0]["requirement"].split(" ≥")[0].split(" ≤")[0] if binding
                                     else "the most binding requirement"))
        ax.set_ylabel(objective)
        ax.set_title("Trade-off: the optimum as the binding requirement moves")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, os.path.join(folder, "tradeoff.png"))
    outlines = os.path.join(folder, "outlines.json")
    if os.path.exists(outlines):
        with open(outlines) as f:
            views = json.load(f)
        styles = {"start": dict(color="0.55", ls="--", lw=1.0), "design": dict(color="C0", ls="-", lw=1.4)}
        fig = outlines_module.three_views([(k, views[k], styles[k]) for k in ("start", "design")],
                                          "Start (dashed) and design (solid)")
        save(fig, os.path.join(folder, "three_views.png"))
    print(f"design plots in {folder}")


if __name__ == "__main__":
    main()
