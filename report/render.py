#!/usr/bin/env python3
"""manta report renderer: figures (PNG + SVG) and one self-contained HTML file.

Reads DIR/report.json, written by `manta report`, and the JSON/CSV outputs it names (coefficient
set, stability indices, turning circles, zig-zag, captive-test table, fits). Writes:

  DIR/figures/<name>.png (and <name>.svg with report.json's "svg": true)   every figure
  DIR/figures/manifest.json                          per figure: files, number of plotted points
  DIR/report.html                                    the report, figures embedded (base64 PNG)

Only the Python standard library and Debian's python3-matplotlib are used.
"""
import base64
import csv
import html
import json
import math
import os
import sys

import matplotlib
import numpy  # comes with python3-matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import outlines  # noqa: E402  (report/outlines.py, beside this file)

# figure.autolayout: tight_layout at the one draw of each file (savefig.bbox "tight" drew every
# figure twice: 12 of the SUBOFF report's 1.8 s of drawing).
plt.rcParams.update({"font.size": 10, "axes.grid": True, "grid.alpha": 0.3, "figure.dpi": 110,
                     "figure.autolayout": True, "legend.fontsize": 9})

DEG = 180 / math.pi


def fail(msg):
    sys.stderr.write("manta report: " + msg + "\n")
    sys.exit(2)


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def read_csv(path):
    try:
        with open(path) as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e}")
    if not rows:
        fail(f"{path}: no rows")
    return rows


def column(rows, key):
    return [float(r[key]) for r in rows]


class Figures:
    """Saves each figure as PNG (and SVG when asked) and remembers how much data it shows.

    With jobs > 1 each figure is drawn into its files in a forked child process (at most `jobs`
    at once) while the next one is built; img() leaves a placeholder that html() fills in once
    every child has finished. On the 2-core development machine drawing in the parent is faster
    (SUBOFF set: 1.9 s against 2.4 s with two children: a fork copies the interpreter's pages as
    it touches them), so the default is 1 (MANTA_REPORT_JOBS sets it)."""

    def __init__(self, folder, svg=False, jobs=1):
        self.folder = folder
        self.svg = svg
        self.jobs = max(1, jobs)
        os.makedirs(folder, exist_ok=True)
        self.manifest = {}
        self.running = {}  # pid -> figure name

    def _draw(self, fig, files):
        for f in files:
            fig.savefig(f)

    def _wait_one(self):
        pid, status = os.waitpid(-1, 0)
        name = self.running.pop(pid, None)
        if name is not None and not (os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0):
            fail(f"figure {name} could not be drawn")

    def save(self, fig, name, caption):
        points = 0
        for ax in fig.axes:
            for line in ax.get_lines():
                points += len(line.get_xdata())
            for coll in ax.collections:
                offsets = coll.get_offsets()
                points += len(offsets) if offsets is not None else 0
            points += len(ax.patches)  # bars (histograms, tornado charts)
        if points == 0:
            fail(f"figure {name} has no data")
        entry = {"png": name + ".png", "points": points, "caption": caption}
        if self.svg:
            entry["svg"] = name + ".svg"
        files = [os.path.join(self.folder, entry[k]) for k in ("png", "svg") if k in entry]
        if self.jobs > 1 and hasattr(os, "fork"):
            while len(self.running) >= self.jobs:
                self._wait_one()
            pid = os.fork()
            if pid == 0:  # the child draws and leaves without running the parent's clean-up
                code = 0
                try:
                    self._draw(fig, files)
                except Exception:  # noqa: BLE001 -- reported by the parent through the exit status
                    import traceback
                    traceback.print_exc()
                    code = 1
                os._exit(code)
            self.running[pid] = name
        else:
            self._draw(fig, files)
        plt.close(fig)
        self.manifest[name] = entry
        return name

    def finish(self):
        """Waits for every figure being drawn."""
        while self.running:
            self._wait_one()

    def img(self, name):
        return f"@@manta-figure:{name}@@"

    def html(self, text):
        """The page with every figure placeholder replaced by the embedded PNG."""
        self.finish()
        for name, entry in self.manifest.items():
            with open(os.path.join(self.folder, entry["png"]), "rb") as f:
                data = base64.b64encode(f.read()).decode()
            cap = html.escape(entry["caption"])
            text = text.replace(self.img(name), f'<figure><img alt="{cap}" src="data:image/png;base64,{data}">'
                                                f"<figcaption>{cap}</figcaption></figure>")
        return text


# ---- vehicle ---------------------------------------------------------------------------------

def vehicle_figure(figs, cset):
    """Three views from the hull strips (x, h, b) of the coefficient set, with origin, CG and CB."""
    strips = cset.get("hull_crossflow", {}).get("strips", [])
    if not strips:
        return None
    xs = [s["x"] for s in strips]
    h = [s["h"] / 2 for s in strips]
    b = [s["b"] / 2 for s in strips]
    # close the outline at the nose and tail ends of the first and last strips
    x0 = xs[0] - strips[0]["dx"] / 2
    x1 = xs[-1] + strips[-1]["dx"] / 2
    X = [x0] + xs + [x1]
    H = [0] + h + [0]
    B = [0] + b + [0]
    mp = cset["mass_properties"]
    cg, cb = mp["cg"], mp["cb"]
    fig = plt.figure(figsize=(10, 3.8))
    # Equal-aspect axes sharing x are outside tight_layout's reach: placed by hand.
    fig.set_layout_engine("none")
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.13, top=0.82)
    gs = fig.add_gridspec(2, 2, width_ratios=[4, 1], hspace=0.45)
    side = fig.add_subplot(gs[0, 0])
    plan = fig.add_subplot(gs[1, 0], sharex=side)
    front = fig.add_subplot(gs[:, 1])
    side.fill_between(X, [-v for v in H], H, color="#9db4c8", lw=0)
    side.plot(X, H, "k-", lw=1, label="hull (cross-flow strips)")
    side.plot(X, [-v for v in H], "k-", lw=1)
    plan.fill_between(X, [-v for v in B], B, color="#9db4c8", lw=0)
    plan.plot(X, B, "k-", lw=1)
    plan.plot(X, [-v for v in B], "k-", lw=1)
    for ax, k in ((side, 2), (plan, 1)):
        ax.plot([0], [0], "k+", ms=12, mew=2, label="moment origin")
        ax.plot([cg[0]], [cg[k]], "o", color="#c0392b", label="CG")
        ax.plot([cb[0]], [cb[k]], "s", mfc="none", color="#1f618d", label="CB")
        ax.set_aspect("equal")
    side.invert_yaxis()  # z down
    side.set_ylabel("z [m] (down)")
    side.set_title("profile", loc="right")
    plan.set_ylabel("y [m] (starboard)")
    plan.set_xlabel("x [m] (forward, from the moment origin)")
    plan.set_title("plan", loc="right")
    side.legend(loc="lower left", bbox_to_anchor=(0, 1.15), ncol=4, fontsize=8)
    r_h, r_b = max(H), max(B)
    t = [2 * math.pi * i / 120 for i in range(121)]
    front.plot([r_b * math.cos(a) for a in t], [r_h * math.sin(a) for a in t], "k-")
    front.fill([r_b * math.cos(a) for a in t], [r_h * math.sin(a) for a in t], color="#9db4c8")
    front.plot([cg[1]], [cg[2]], "o", color="#c0392b")
    front.plot([cb[1]], [cb[2]], "s", mfc="none", color="#1f618d")
    front.set_aspect("equal")
    front.invert_yaxis()
    front.set_xlabel("y [m]")
    front.set_ylabel("z [m]")
    front.set_title("front (largest section)")
    return figs.save(fig, "vehicle", "Three views of the hull from the coefficient set's cross-flow strips "
                                     "(appendages are not part of the strips), with the moment origin, CG and CB.")


# ---- fits --------------------------------------------------------------------------------------

TESTS = {  # test: (regressor symbol in the model strings, axis label, regressor from a CSV row, equations)
    "drift": ("v'", "v' = −sin β", lambda r: -math.sin(float(r["drift_deg"]) / DEG), "YN"),
    "incidence": ("w'", "w' = sin α", lambda r: math.sin(float(r["incidence_deg"]) / DEG), "ZM"),
    "arm_yaw": ("r'", "r' = L/R", None, "YN"),
    "arm_pitch": ("q'", "q' = L/R", None, "ZM"),
    "rudder": ("dr", "δr [rad]", lambda r: float(r["rudder_deg"]) / DEG, "YN"),
    "stern_planes": ("ds", "δs [rad]", lambda r: float(r["stern_planes_deg"]) / DEG, "ZM"),
}


def model_terms(model, coefs):
    """(value, basis) pairs of a model string "Y' = Yv v' + Yv|v| v'|v'|"; basis: 0 (a constant,
    e.g. Zq_0: the load at zero rotation), 1, 2 (x|x|), 3."""
    rhs = model.split("=", 1)[1].split("(")[0]
    terms = []
    for t in rhs.split("+"):
        parts = t.strip().split(" ", 1)
        name, basis = parts[0], (parts[1] if len(parts) > 1 else "")
        power = 0 if not basis else 2 if "|" in basis else 3 if ("^3" in basis or "³" in basis) else 1
        terms.append((coefs[name]["value"], power, name))
    return terms


def evaluate(terms, x, only_linear=False):
    y = 0.0
    for value, power, _ in terms:
        if power == 0:
            y += value
        elif power == 1:
            y += value * x
        elif not only_linear:
            y += value * (x * abs(x) if power == 2 else x ** 3)
    return y


def fit_figures(figs, rows, fits, length):
    by_model = {}
    for f in fits:
        by_model.setdefault(f["model"], {})[f["name"]] = f
    names = []
    for test, (sym, label, regressor, eqs) in TESTS.items():
        data = [r for r in rows if r["test"] == test]
        if len(data) < 2:
            continue
        if regressor is None:  # rotating arm: r' = q' = L/R, R = 0 is the straight tow
            xs = [length / float(r["arm_radius_m"]) for r in data]
        else:
            xs = [regressor(r) for r in data]
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
        shown = 0
        for ax, eq in zip(axes, eqs):
            ys = [float(r[eq + "p"]) for r in data]
            ax.plot(xs, ys, "o", color="#1f618d", label="captive tests")
            model = next((m for m in by_model if m.startswith(eq + "'") and f" {sym}" in m.split("=")[1]), None)
            if model:
                coefs = by_model[model]
                terms = model_terms(model, coefs)
                lo = min(min(xs), 0.0)
                hi = max(max(xs), 0.0)
                grid = [lo + (hi - lo) * i / 200 for i in range(201)]
                first = coefs[next(n for _, p, n in terms if p == 1)]
                ax.plot(grid, [evaluate(terms, x) for x in grid], "-", color="#c0392b",
                        label=f"fit, R² = {first['r_squared']:.5f}")
                ax.plot(grid, [evaluate(terms, x, True) for x in grid], "--", color="#7f8c8d",
                        label="linear part")
                # linear range: where the nonlinear part is within 10 % of the linear part
                lin = [x for x in grid if abs(evaluate(terms, x) - evaluate(terms, x, True))
                       <= 0.1 * abs(evaluate(terms, x, True)) + 1e-15]
                if lin:
                    ax.axvspan(min(lin), max(lin), color="#f4d03f", alpha=0.25, label="linear range (±10 %)")
                text = "\n".join(f"{n} = {coefs[n]['value']:.4g} ± {coefs[n]['stderr']:.1g}" for _, _, n in terms)
                ax.text(0.02, 0.02, text, transform=ax.transAxes, fontsize=8, va="bottom",
                        bbox=dict(fc="white", ec="#bbbbbb", alpha=0.9))
            ax.set_xlabel(label)
            ax.set_ylabel(f"{eq}' (prime)")
            ax.set_title(f"{eq}' in the {test.replace('_', ' ')} test")
            ax.legend(loc="upper right", fontsize=8)
            shown += len(ys)
        names.append(figs.save(fig, f"fit_{test}", f"{' and '.join(e + chr(39) for e in eqs)} against {label} "
                                                    f"({test.replace('_', ' ')} test): captive tests, fitted curve "
                                                    f"(Ceres), its linear part and the range where it is linear."))
    return names


# ---- maneuvers -----------------------------------------------------------------------------------

def turn_figures(figs, turns, length, tag, title):
    """Track with advance, transfer, tactical and steady diameters; time histories."""
    if not turns:
        return []
    fig, ax = plt.subplots(figsize=(7.5, 7))
    colours = ["#1f618d", "#c0392b", "#27ae60", "#8e44ad", "#d35400"]
    for i, t in enumerate(turns):
        rows, m = t["rows"], t["metrics"]
        c = colours[i % len(colours)]
        x, y = column(rows, "x0_m"), column(rows, "y0_m")
        ax.plot(y, x, "-", color=c, lw=1.6,
                label=f"{t['label']}: TD {m['tactical_diameter_over_L']:.2f} L, SD "
                      f"{m['steady_turning_diameter_over_L']:.2f} L")
        sgn = 1 if m.get("turn_direction") == "starboard" else -1
        if i == 0:  # mark the metrics of the first turn
            adv, tr, td = m["advance_m"], m["transfer_m"], m["tactical_diameter_m"]
            ax.annotate("", xy=(0, adv), xytext=(0, 0), arrowprops=dict(arrowstyle="<->", color="k"))
            ax.text(0.02 * length * -sgn, adv / 2, f"advance\n{adv:.1f} m", ha="right" if sgn > 0 else "left",
                    fontsize=8)
            ax.annotate("", xy=(sgn * tr, adv), xytext=(0, adv), arrowprops=dict(arrowstyle="<->", color="k"))
            ax.text(sgn * tr / 2, adv * 1.03, f"transfer {tr:.1f} m", ha="center", fontsize=8)
            ax.annotate("", xy=(sgn * td, 0.25 * adv), xytext=(0, 0.25 * adv),
                        arrowprops=dict(arrowstyle="<->", color="#555555"))
            ax.text(sgn * td / 2, 0.28 * adv, f"tactical diameter {td:.1f} m", ha="center", fontsize=8)
            # steady circle: centre from a least-squares (Kasa) circle through the last 30 % of the
            # track, diameter from the metrics (2 U_h / |dψ/dt|)
            n = len(x)
            P = numpy.array([(y[k], x[k]) for k in range(int(0.7 * n), n)])
            A = numpy.c_[P[:, 0], P[:, 1], numpy.ones(len(P))]
            a, bq, _ = numpy.linalg.lstsq(A, -(P[:, 0] ** 2 + P[:, 1] ** 2), rcond=None)[0]
            cx, cy = -a / 2, -bq / 2
            sd = m["steady_turning_diameter_m"]
            circ = [2 * math.pi * k / 180 for k in range(181)]
            ax.plot([cx + sd / 2 * math.cos(a) for a in circ], [cy + sd / 2 * math.sin(a) for a in circ], ":",
                    color="#555555", lw=1, label=f"steady circle, diameter {sd:.1f} m")
    ax.plot([0], [0], "k^", ms=8, label="execute (rudder put over)")
    ax.set_xlabel("y0 [m] (starboard)")
    ax.set_ylabel("x0 [m] (north, initial heading)")
    ax.set_aspect("equal")
    ax.set_title(title)
    ax.legend(loc="lower left", bbox_to_anchor=(0, 1.06), fontsize=8)
    track = figs.save(fig, f"{tag}_track", f"{title}: track of the body origin, with advance, transfer, tactical "
                                           f"and steady turning diameters of the first turn marked.")
    fig, axes = plt.subplots(3, 2, figsize=(10, 8), sharex=True)
    series = [("U_m_s", "speed U [m/s]"), ("r_deg_s", "yaw rate r [°/s]"), ("beta_deg", "drift β [°]"),
              ("phi_deg", "heel φ [°]"), ("z0_m", "depth change z0 [m]"), ("theta_deg", "pitch θ [°]")]
    for ax, (key, label) in zip(axes.flat, series):
        for i, t in enumerate(turns):
            ax.plot(column(t["rows"], "t_s"), column(t["rows"], key), color=colours[i % len(colours)],
                    label=t["label"])
        ax.set_ylabel(label)
        if key == "z0_m":
            ax.invert_yaxis()
    for ax in axes[-1]:
        ax.set_xlabel("time after execute [s]")
    axes[0][0].legend(fontsize=8)
    hist = figs.save(fig, f"{tag}_histories", f"{title}: time histories of speed, yaw rate, drift, heel, depth "
                                              f"and pitch.")
    return [track, hist]


def zigzag_figure(figs, z):
    if not z:
        return None
    rows, m = z["rows"], z["metrics"]
    t = column(rows, "t_s")
    fig, ax = plt.subplots(figsize=(10, 3.8))
    ax.plot(t, column(rows, "psi_deg"), color="#1f618d", label="heading ψ [°]")
    ax.plot(t, column(rows, "dr_deg"), color="#c0392b", label="rudder δr [°]")
    # The overshoots are the heading extremes after each rudder reversal (the metrics give their
    # angles; the peaks are found in the sampled heading).
    psi = column(rows, "psi_deg")
    peaks = [k for k in range(1, len(psi) - 1) if (psi[k] - psi[k - 1]) * (psi[k + 1] - psi[k]) < 0]
    for k, (angle, p) in enumerate(zip(m.get("overshoot_angles_deg", []), peaks)):
        ax.plot([t[p]], [psi[p]], "v" if psi[p] > 0 else "^", color="k", ms=7)
        ax.annotate(f"overshoot {k + 1}: {angle:.1f}°", (t[p], psi[p]), textcoords="offset points",
                    xytext=(6, 8 if psi[p] > 0 else -14), fontsize=8)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("angle [°]")
    ax.set_title(z["label"])
    ax.legend(loc="lower right")
    return figs.save(fig, "zigzag", f"{z['label']}: heading and rudder, overshoots marked.")


def eigen_figure(figs, stab):
    eig = stab.get("linearised_6dof", {}).get("eigenvalues", [])
    if not eig:
        return None
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for e in eig:
        re, im = e["lambda_prime"]
        hor = e.get("horizontal_share", 0) > 0.5
        ax.plot([re], [im], "o" if hor else "s", color="#c0392b" if re > 0 else "#1f618d", ms=7, mfc="none")
    ax.plot([], [], "o", color="k", mfc="none", label="horizontal-plane mode")
    ax.plot([], [], "s", color="k", mfc="none", label="vertical-plane mode")
    ax.plot([], [], "-", color="#c0392b", label="unstable (Re > 0)")
    ax.axvline(0, color="k", lw=1)
    ax.set_xlabel("Re λ′ (λ L/U)")
    ax.set_ylabel("Im λ′")
    ax.set_title("eigenvalues of the linearised 6-DoF model")
    ax.legend(fontsize=8)
    return figs.save(fig, "eigenvalues", "Eigenvalues of the linearised six-degree-of-freedom model "
                                         "(prime time L/U); a root right of the axis grows.")


# ---- HTML ---------------------------------------------------------------------------------------

CSS = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222;line-height:1.4}
h1{border-bottom:2px solid #1f618d}h2{color:#1f618d;margin-top:1.8em}table{border-collapse:collapse;margin:1em 0}
td,th{border:1px solid #ccc;padding:3px 8px;text-align:right;font-size:0.9em}th{background:#eef3f7}
td.l,th.l{text-align:left}figure{margin:1em 0}img{max-width:100%}figcaption{font-size:0.9em;color:#555}
.bad{color:#c0392b;font-weight:bold}.good{color:#1e8449;font-weight:bold}.note{font-size:0.9em;color:#555}"""


def table(headers, rows, left=1):
    out = ["<table><tr>" + "".join(f'<th class="{"l" if i < left else ""}">{html.escape(h)}</th>'
                                   for i, h in enumerate(headers)) + "</tr>"]
    for r in rows:
        out.append("<tr>" + "".join(f'<td class="{"l" if i < left else ""}">{c}</td>' for i, c in enumerate(r))
                   + "</tr>")
    return "\n".join(out) + "</table>"


def fmt(v, digits=4):
    if v is None:
        return "–"
    if isinstance(v, str):
        return html.escape(v)
    return f"{v:.{digits}g}"


def margin_figure(figs, stab):
    """G_h and G_v against the stability boundary; the speed against the vertical critical speed."""
    h, v = stab["horizontal"], stab["vertical"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 2.8), gridspec_kw={"width_ratios": [3, 2]})
    names, values = ["G_h (horizontal)", "G_v (vertical, no BG)"], [h["G_h"], v["G_v"]]
    colours = ["#1e8449" if g > 0 else "#c0392b" for g in values]
    a.barh(names, values, color=colours)
    a.axvline(0, color="k", lw=1.5)
    span = max(1.0, max(abs(g) for g in values) * 1.25)
    a.set_xlim(-span, span)
    for k, g in enumerate(values):
        a.text(g, k, f" {g:+.3f} ", va="center", ha="right" if g >= 0 else "left", fontsize=9, color="white",
               fontweight="bold")
    a.text(0.03 * span, -0.62, "stable →", fontsize=8, color="#1e8449", va="center")
    a.text(-0.03 * span, -0.62, "← unstable", fontsize=8, color="#c0392b", ha="right", va="center")
    a.set_ylim(-0.85, 1.5)
    a.set_xlabel("stability index G [-] (boundary G = 0)")
    a.set_title("stability indices and their margin")
    cs, U = v.get("critical_speed_m_s"), v.get("speed_m_s")
    if cs and U:
        b.barh(["speed of the analysis", "vertical critical speed"], [U, cs], color=["#1f618d", "#7f8c8d"])
        b.axvline(cs, color="#7f8c8d", ls="--", lw=1)
        b.set_xlabel("speed [m/s]")
        b.set_title(f"vertical: margin {cs - U:+.2f} m/s")
    else:
        b.plot([0], [0])
        b.set_title("no vertical critical speed")
    return figs.save(fig, "stability_margins", "Stability indices against the boundary G = 0, and the approach "
                                               "speed against the vertical critical speed.")


def stability_section(stab, figs):
    h, v = stab["horizontal"], stab["vertical"]
    gh, gv = h["G_h"], v["G_v"]
    def verdict(g):
        return '<span class="good">stable</span>' if g > 0 else '<span class="bad">unstable</span>'
    rows = [
        ["G_h (horizontal, straight-line stability)", fmt(gh), verdict(gh),
         f"{gh:+.3f} from the boundary G_h = 0"],
        ["G_v (vertical, hydrodynamic terms only: no BG)", fmt(gv), verdict(gv),
         f"{gv:+.3f} from the boundary G_v = 0"],
    ]
    cs = v.get("critical_speed_m_s")
    if "stable_at_speed" in v:
        rows.append([f"vertical motion with the hydrostatic moment (BG) at {v['speed_m_s']:.3g} m/s", "",
                     verdict(1 if v["stable_at_speed"] else -1),
                     f"{cs - v['speed_m_s']:+.3g} m/s from the critical speed {cs:.3g} m/s" if cs else "–"])
    s = ["<h2 id='stability'>Stability</h2>",
         "<p>G is the stability index of the linear sway–yaw (horizontal) or heave–pitch (vertical) equations: "
         "positive means a small disturbance dies out and the boat holds a straight course (or depth) with the "
         "controls fixed; negative means it diverges into a turn (or a depth excursion) and must be steered. "
         "G_v leaves out the hydrostatic righting moment of BG, which stabilises the vertical motion below "
         "the critical speed. "
         "In the horizontal plane G_h = 1 − l′v/l′r: the sway lever l′v = N′v/Y′v says where the "
         "destabilising side force of a drift acts, the yaw lever l′r = (N′r − m′x′G)/(Y′r − m′) where the "
         "damping of a yaw rate acts; the boat is stable when the damping acts farther aft. G is therefore "
         "the margin itself: the farther above 0, the more stable.</p>",
         table(["index", "value", "verdict", "margin"], rows), figs.img(margin_figure(figs, stab))]
    rows = [["sway lever l′v = N′v/Y′v", fmt(h.get("lever_sway_lv_prime"))],
            ["yaw lever l′r = (N′r − m′x′G)/(Y′r − m′)", fmt(h.get("lever_yaw_lr_prime"))],
            ["sway neutral point, aft of the nose [m]", fmt(h.get("sway_neutral_point_aft_of_nose_m"))],
            ["heave lever l′w", fmt(v.get("lever_heave_lw_prime"))],
            ["pitch lever l′q", fmt(v.get("lever_pitch_lq_prime"))],
            ["heave neutral point, aft of the nose [m]", fmt(v.get("heave_neutral_point_aft_of_nose_m"))],
            ["vertical critical speed [m/s]", fmt(v.get("critical_speed_m_s"))],
            ["stern-plane reversal speed [m/s]", fmt(v.get("stern_plane_reversal_speed_m_s"))],
            ["speed of this analysis [m/s]", fmt(v.get("speed_m_s"))]]
    s.append(table(["quantity", "value"], rows))
    cs = v.get("critical_speed_m_s")
    if cs:
        s.append(f"<p>Below the critical speed {cs:.3g} m/s the hydrostatic righting moment keeps the vertical "
                 f"motion stable; above it the hydrodynamic moment wins. At {v['speed_m_s']:.3g} m/s the margin is "
                 f"{cs - v['speed_m_s']:+.3g} m/s.</p>")
    roots = ", ".join(f"{r[0]:+.4f}{r[1]:+.4f}i" for r in h.get("roots_prime", []))
    s.append(f"<p>Horizontal roots (prime): {roots}. Vertical roots: "
             + ", ".join(f"{r[0]:+.4f}{r[1]:+.4f}i" for r in v.get("roots_prime", [])) + ".</p>")
    e = eigen_figure(figs, stab)
    if e:
        s.append(figs.img(e))
    return "\n".join(s)


def coefficient_section(cset, ref, fits):
    stderr = {f["name"]: f for f in fits}
    rows = []
    for key, c in sorted(cset["coefficients"].items()):
        r = ref["coefficients"].get(key) if ref else None
        rv = r["value"] if r else None
        diff = f"{100 * (c['value'] - rv) / abs(rv):+.1f} %" if rv else "–"
        se = stderr[key]["stderr"] if key in stderr else c.get("stderr")
        rows.append([html.escape(key), fmt(c["value"]), fmt(se, 2), fmt(rv), diff,
                     html.escape(c.get("source", "")[:140])])
    return table(["coefficient", "value", "std. error", "reference", "difference", "source"], rows, left=1)


# ---- coefficient sets side by side (manta report --compare) ------------------------------------

# The derivatives a maneuvering comparison turns on (sway/yaw, heave/pitch, rotary, control).
COMPARE_KEYS = ["Yv", "Nv", "Yr", "Nr", "Zw", "Mw", "Zq", "Mq", "Ydr", "Ndr", "Zds", "Mds"]


def std_uncertainty(c):
    """Combined standard uncertainty of a coefficient: the fit's standard error and U_num/2 (U_num is the
    grid study's 95 % expanded uncertainty, coverage factor 2), added in quadrature; None when neither."""
    se, un = c.get("stderr"), c.get("u_num")
    if se is None and un is None:
        return None
    return math.hypot(se or 0.0, (un or 0.0) / 2.0)


def compare_sets_section(figs, sets, ref):
    """sets: [(label, set JSON)], the report's own set first. A table of every coefficient any set has, each
    value with its standard uncertainty and its difference from the reference, and a figure of the key
    derivatives as ratios to the reference (or to the first set without one)."""
    keys = sorted(set().union(*(s["coefficients"].keys() for _, s in sets)))
    headers = ["coefficient"] + [lbl for lbl, _ in sets] + (["reference"] if ref else [])
    rows = []
    for k in keys:
        r = ref["coefficients"].get(k, {}).get("value") if ref else None
        row = [html.escape(k)]
        for _, s in sets:
            c = s["coefficients"].get(k)
            if c is None:
                row.append("–")
                continue
            u = std_uncertainty(c)
            cell = fmt(c["value"]) + (f" ± {u:.2g}" if u is not None else "")
            if r:
                cell += f" ({100 * (c['value'] - r) / abs(r):+.0f} %)"
            row.append(cell)
        if ref:
            row.append(fmt(r))
        rows.append(row)
    text = ["<h2>Coefficient sets side by side</h2>",
            "<p>Every set on this set's length and origin. Each value ± its standard uncertainty "
            "u = √(stderr² + (U_num/2)²) where the set records them"
            + ("; in brackets the difference from the reference, (value − reference) / |reference|" if ref else "")
            + ".</p>", table(headers, rows)]
    base = ref if ref else sets[0][1]
    ks = [k for k in COMPARE_KEYS if base["coefficients"].get(k, {}).get("value")
          and any(k in s["coefficients"] for _, s in sets)]
    if ks:
        fig, ax = plt.subplots(figsize=(9, 4.2))
        width = 0.8 / len(sets)
        for i, (lbl, s) in enumerate(sets):
            xs, ys, es = [], [], []
            for j, k in enumerate(ks):
                c = s["coefficients"].get(k)
                if c is None:
                    continue
                b = base["coefficients"][k]["value"]
                u = std_uncertainty(c)
                xs.append(j - 0.4 + width * (i + 0.5))
                ys.append(c["value"] / b)
                es.append(2 * u / abs(b) if u is not None else 0.0)
            ax.bar(xs, ys, width=width * 0.9, yerr=es, capsize=2, label=lbl)
        ax.axhline(1.0, color="k", lw=0.8)
        ax.axhline(0.0, color="0.5", lw=0.5)
        ax.set_xticks(range(len(ks)))
        ax.set_xticklabels([k[0] + "′" + k[1:] for k in ks])
        ax.set_ylabel("value / " + ("reference" if ref else sets[0][0]))
        ax.legend(fontsize=8)
        ax.grid(axis="y", alpha=0.3)
        name = figs.save(fig, "compare_coefficients",
                         "Key derivatives of each set as a ratio to the " + ("reference" if ref else "first set")
                         + " (bars: ±2u where the set records an uncertainty).")
        text.append(figs.img(name))
    return "\n".join(text)


# ---- uncertainty (manta uncertainty) -----------------------------------------------------------

UNC_LABELS = {"tactical_diameter": ("tactical diameter / L", "L"), "advance": ("advance / L", "L"),
              "transfer": ("transfer / L", "L"), "steady_diameter": ("steady diameter / L", "L"),
              "Gh": ("G_h", ""), "Gv": ("G_v", ""), "critical_speed": ("critical speed U* [m/s]", ""),
              "overshoot_1": ("1st overshoot [°]", "deg"), "overshoot_2": ("2nd overshoot [°]", "deg")}


def unc_scale(name, L):
    kind = UNC_LABELS.get(name, (name, ""))[1]
    return 1.0 / L if kind == "L" else (180.0 / math.pi if kind == "deg" else 1.0)


def uncertainty_coefficient_figure(figs, coefs):
    rows = [c for c in coefs if c["sigma_used"] and c["value"] and float(c["value"]) != 0]
    if not rows:
        return None
    rel = [(c["coefficient"], 200 * float(c["sigma_used"]) / abs(float(c["value"])),
            "U_num" in c["components"], "user" in c["components"]) for c in rows]
    rel.sort(key=lambda r: r[1])
    fig, ax = plt.subplots(figsize=(7.5, max(3.0, 0.22 * len(rel) + 1.2)))
    colours = ["tab:orange" if u else ("tab:blue" if n else "tab:grey") for _, _, n, u in rel]
    ax.barh(range(len(rel)), [r[1] for r in rel], color=colours)
    ax.set_yticks(range(len(rel)))
    ax.set_yticklabels([r[0] for r in rel], fontsize=7)
    ax.set_xscale("log")
    ax.set_xlabel("95 % half-width 2σ / |value| [%]")
    ax.grid(True, axis="x", which="both", alpha=0.3)
    from matplotlib.patches import Patch
    ax.legend(handles=[Patch(color="tab:blue", label="with U_num (three meshes)"),
                       Patch(color="tab:grey", label="fit σ only"),
                       Patch(color="tab:orange", label="with a user spread")], fontsize=8, loc="lower right")
    ax.set_title("Coefficients with their uncertainty (±2σ as a share of the value)")
    return figs.save(fig, "uncertainty_coefficients",
                     "Each coefficient's 95 % half-width 2σ relative to its value: the discretisation uncertainty "
                     "U_num (three meshes) and fit covariance, plus any user-given spread.")


def uncertainty_track_figure(figs, tracks, L):
    by = {}
    for r in tracks:
        by.setdefault(r["sample"], []).append((float(r["x0 [m]"]) / L, float(r["y0 [m]"]) / L))
    nominal = by.pop("nominal", None)
    if not by or not nominal:
        return None
    fig, ax = plt.subplots(figsize=(6.5, 6.5))
    for k, pts in by.items():
        ax.plot([p[1] for p in pts], [p[0] for p in pts], color="tab:blue", alpha=0.12, lw=0.7)
    ax.plot([p[1] for p in nominal], [p[0] for p in nominal], color="black", lw=1.8, label="nominal set")
    ax.plot([], [], color="tab:blue", alpha=0.5, label=f"{len(by)} Monte Carlo samples")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("y0 / L (transfer)")
    ax.set_ylabel("x0 / L (advance)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Turning circle: the band of tracks")
    return figs.save(fig, "uncertainty_tracks", "The turning tracks of the first Monte Carlo samples (blue) around the "
                     "nominal set's track (black), body origin, approach along +x0.")


def uncertainty_histogram_figure(figs, samples, stats, L):
    names = [s["name"] for s in stats if s["count"] > 1 and s["std"]]
    if not names:
        return None
    cols = 3
    rows_n = (len(names) + cols - 1) // cols
    fig, axes = plt.subplots(rows_n, cols, figsize=(10, 2.8 * rows_n), squeeze=False)
    by = {s["name"]: s for s in stats}
    header = {k.split(" [")[0]: k for k in samples[0].keys()}
    for i, name in enumerate(names):
        ax = axes[i // cols][i % cols]
        st = by[name]
        f = unc_scale(name, L)
        vals = [float(r[header[name]]) * f for r in samples if r[header[name]] != ""]
        ax.hist(vals, bins=30, color="tab:blue", alpha=0.7, density=True)
        lo, hi = st["lower_95"] * f, st["upper_95"] * f
        ax.axvspan(lo, hi, color="tab:blue", alpha=0.08)
        ax.axvline(st["nominal"] * f, color="black", lw=1.2, label="nominal")
        if st.get("first_order_std"):
            sd = st["first_order_std"] * f
            xs = [st["nominal"] * f + sd * (k / 25.0 - 4) for k in range(201)]
            ax.plot(xs, [math.exp(-0.5 * ((x - st["nominal"] * f) / sd) ** 2) / (sd * math.sqrt(2 * math.pi))
                         for x in xs], color="tab:red", lw=1, label="first order")
        if name in ("Gh", "Gv"):
            ax.axvline(0, color="tab:red", ls=":", lw=1)
        ax.set_title(UNC_LABELS.get(name, (name,))[0], fontsize=9)
        ax.tick_params(labelsize=7)
        if i == 0:
            ax.legend(fontsize=7)
    for j in range(len(names), rows_n * cols):
        axes[j // cols][j % cols].axis("off")
    fig.suptitle("Distributions of the metrics and stability indices (shaded: 95 % interval)")
    return figs.save(fig, "uncertainty_histograms", "Monte Carlo histograms of each metric with the nominal value, "
                     "the 95 % interval and the first-order normal density from the sensitivities.")


def uncertainty_tornado_figure(figs, ranking, L):
    metrics = [m for m in ("tactical_diameter", "Gh", "Gv", "overshoot_1") if ranking.get(m)]
    if not metrics:
        return None
    fig, axes = plt.subplots(1, len(metrics), figsize=(3.6 * len(metrics), 3.8), squeeze=False)
    for ax, m in zip(axes[0], metrics):
        top = [c for c in ranking[m] if c["contribution"] > 0][:8][::-1]
        f = unc_scale(m, L)
        vals = [c["derivative"] * c["sigma"] * f for c in top]
        ax.barh(range(len(top)), [2 * abs(v) for v in vals], left=[-abs(v) for v in vals],
                color=["tab:red" if v > 0 else "tab:blue" for v in vals])
        ax.set_yticks(range(len(top)))
        ax.set_yticklabels([c["coefficient"] for c in top], fontsize=8)
        ax.axvline(0, color="black", lw=0.8)
        ax.set_title(UNC_LABELS.get(m, (m,))[0], fontsize=9)
        ax.set_xlabel("± |∂/∂c'| σ", fontsize=8)
        ax.tick_params(labelsize=7)
    fig.suptitle("Which coefficients matter (red: raising the coefficient raises the metric)")
    return figs.save(fig, "uncertainty_tornado", "Tornado chart: each coefficient's first-order contribution "
                     "|∂metric/∂c'| σ(c'), largest at the top.")


def uncertainty_section(figs, unc, L):
    res = unc["result"]
    out = ["<h2>Uncertainty</h2>",
           f"<p>{res['options']['samples']} Monte Carlo samples (seed {res['options']['seed']}, "
           f"{res['options']['threads']} threads, {res['wall_time_s']:.2f} s) of the coefficients' joint distribution: "
           "the fits' covariances, the discretisation uncertainty U_num as an independent term (U_num = 2σ) and any "
           "user-given spread. The first-order σ is √(g Σ gᵀ) from the sensitivities g at the nominal set. "
           "U_num measures the solver's discretisation error only, not the error of its physical model.</p>"]
    rows = []
    for st in res["statistics"]:
        f = unc_scale(st["name"], L)
        g = lambda k: st[k] * f if st.get(k) is not None else None  # noqa: E731
        rows.append([html.escape(UNC_LABELS.get(st["name"], (st["name"],))[0]), fmt(g("nominal")), fmt(g("mean")),
                     fmt(g("mean_standard_error"), 2), fmt(g("std"), 3), fmt(g("first_order_std"), 3),
                     f"[{fmt(g('lower_95'))}, {fmt(g('upper_95'))}]", str(st["count"])])
    out.append(table(["quantity", "nominal", "MC mean", "MC s.e.", "MC σ", "first-order σ", "95 % interval", "n"],
                     rows))
    p = res["probabilities"]
    out.append(f"<p>P(G_h &lt; 0) = {p['Gh_negative']['p']:.4f} ± {p['Gh_negative']['standard_error']:.4f}, "
               f"P(G_v &lt; 0) = {p['Gv_negative']['p']:.4f} ± {p['Gv_negative']['standard_error']:.4f} "
               "(binomial standard errors).</p>")
    for name in (uncertainty_track_figure(figs, unc["tracks"], L),
                 uncertainty_histogram_figure(figs, unc["samples"], res["statistics"], L),
                 uncertainty_tornado_figure(figs, res["ranking"], L),
                 uncertainty_coefficient_figure(figs, unc["coefficients"])):
        if name:
            out.append(figs.img(name))
    for m in ("tactical_diameter", "Gh"):
        top = [c for c in res["ranking"].get(m, []) if c["contribution"] > 0][:5]
        if top:
            out.append(f"<p><b>The five coefficients that matter most for {html.escape(UNC_LABELS[m][0])}</b>:</p>")
            out.append(table(["coefficient", "∂/∂c'", "σ(c')", "|∂/∂c'| σ", "share of variance"],
                             [[html.escape(c["coefficient"]), fmt(c["derivative"]), fmt(c["sigma"], 3),
                               fmt(c["contribution"] * unc_scale(m, L), 3), f"{100 * c['variance_share']:.1f} %"]
                              for c in top]))
    rows = [[html.escape(c["coefficient"]), fmt(float(c["value"])), fmt(float(c["fit_stderr"]), 2) if c["fit_stderr"]
             else "–", fmt(float(c["u_num"]), 2) if c["u_num"] else "–",
             fmt(float(c["sigma_used"]), 2) if c["sigma_used"] else "–", html.escape(c["components"])]
            for c in unc["coefficients"] if c["sigma_used"]]
    out.append("<p><b>Coefficients with their uncertainty</b> (prime units):</p>")
    out.append(table(["coefficient", "value", "fit σ", "U_num", "σ used", "made of"], rows))
    return "\n".join(out)


def main():
    if len(sys.argv) != 2:
        fail("usage: render.py DIR (with DIR/report.json from manta report)")
    folder = sys.argv[1]
    rep = read_json(os.path.join(folder, "report.json"))
    path = lambda p: p if os.path.isabs(p) else os.path.join(folder, p)  # noqa: E731
    cset = read_json(path(rep["set"]))
    ref = read_json(path(rep["reference_set"])) if rep.get("reference_set") else None
    stab = read_json(path(rep["stability"]))
    figs = Figures(os.path.join(folder, "figures"), svg=bool(rep.get("svg", False)),
                   jobs=int(os.environ.get("MANTA_REPORT_JOBS", "1")))
    L = cset["reference"]["length"]

    def load_turn(t):
        return {"label": t["label"], "rows": read_csv(path(t["dir"]) + "/turning_circle.csv"),
                "metrics": read_json(path(t["dir"]) + "/turning_circle.json")["metrics"]}

    turns = [load_turn(t) for t in rep.get("turns", [])]
    compare = [load_turn(t) for t in rep.get("compare", [])]
    zig = None
    if rep.get("zigzag"):
        z = rep["zigzag"]
        zig = {"label": z["label"], "rows": read_csv(path(z["dir"]) + "/zigzag.csv"),
               "metrics": read_json(path(z["dir"]) + "/zigzag.json")["metrics"]}
    fits = read_json(path(rep["fits"]))["coefficients"] if rep.get("fits") else []
    unc = None
    if rep.get("uncertainty"):
        u = rep["uncertainty"]
        unc = {"result": read_json(path(u["json"])), "samples": read_csv(path(u["samples"])),
               "tracks": read_csv(path(u["tracks"])), "coefficients": read_csv(path(u["coefficients"]))}
    captive = read_csv(path(rep["captive"])) if rep.get("captive") else []

    v = cset["vehicle"]
    mp = cset["mass_properties"]
    out = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(rep['title'])}</title>"
           f"<style>{CSS}</style></head><body>", f"<h1>{html.escape(rep['title'])}</h1>",
           f"<p class='note'>manta report of {html.escape(rep['input'])}; coefficient set "
           f"{html.escape(rep['set'])}. Prime system: L = {L} m ({html.escape(cset['reference']['length_name'])}), origin "
           f"{cset['reference']['origin_aft_of_nose']} m aft of the nose, ρ = {cset['reference']['rho']} kg/m³.</p>",
           "<h2>Vehicle</h2>"]
    if rep.get("three_view_svg"):  # the geometry's own three views (vehicle file input)
        with open(path(rep["three_view_svg"])) as f:
            svg = f.read()
        svg = svg[svg.find("<svg"):]
        out.append(f"<figure>{svg}<figcaption>Three views of the geometry ({html.escape(rep['input'])}), the "
                   "surface the captive tests were computed on.</figcaption></figure>")
    if rep.get("outlines"):  # other vehicles' three views drawn over this one's (manta design --report)
        with open(path(rep["outlines"])) as f:
            views = json.load(f)
        styles = [dict(color="C0", ls="-", lw=1.4)] + [dict(color=f"C{k + 1}", ls="--", lw=1.0)
                                                        for k in range(len(views) - 1)]
        fig = outlines.three_views([(v["label"], v["outline"], st) for v, st in zip(views, styles)],
                                   f"{views[0]['label']} (solid) against " +
                                   ", ".join(v["label"] for v in views[1:]) + " (dashed)")
        name = figs.save(fig, "three_views_compared",
                         "Three views of this vehicle (solid) with the compared vehicles' outlines (dashed): hull "
                         "profile and each appendage's planform.")
        out.append(figs.img(name))
    vf = vehicle_figure(figs, cset)
    if vf:
        out.append(figs.img(vf))
    inertia = mp["inertia"]
    out.append(table(["particular", "value"], [
        ["name", html.escape(v.get("name", ""))], ["configuration", html.escape(v.get("configuration", ""))],
        ["reference length L [m]", fmt(L)], ["mass [kg]", fmt(mp["mass"])], ["buoyancy [N]", fmt(mp["buoyancy"])],
        ["CG (x, y, z) from the origin [m]", ", ".join(fmt(c) for c in mp["cg"])],
        ["CB (x, y, z) from the origin [m]", ", ".join(fmt(c) for c in mp["cb"])],
        ["Ixx, Iyy, Izz [kg m²]", ", ".join(fmt(inertia[k]) for k in ("Ixx", "Iyy", "Izz"))],
        ["reference speed [m/s]", fmt(cset["reference"].get("speed"))]]))
    est = cset.get("estimates", [])
    if est:
        out.append("<p><b>Estimates</b> (values not measured or computed for this vehicle; see the set's notes): "
                   + ", ".join(html.escape(e if isinstance(e, str) else e.get("key", str(e))) for e in est) + ".</p>")
    out.append(stability_section(stab, figs))
    out.append("<h2>Turning circles</h2>")
    for name in turn_figures(figs, turns, L, "turn", "Turning circles at several rudder angles"):
        out.append(figs.img(name))
    if turns:
        keys = [("advance_over_L", "advance / L"), ("transfer_over_L", "transfer / L"),
                ("tactical_diameter_over_L", "tactical diameter / L"),
                ("steady_turning_diameter_over_L", "steady diameter / L"), ("speed_ratio", "speed ratio"),
                ("drift_angle_deg", "drift [°]"), ("steady_heel_deg", "steady heel [°]"),
                ("max_heel_deg", "max heel [°]")]
        out.append(table(["turn"] + [k[1] for k in keys],
                         [[html.escape(t["label"])] + [fmt(t["metrics"].get(k[0])) for k in keys] for t in turns]))
    compare_sets = [(c["label"], read_json(path(c["set"]))) for c in rep.get("compare_sets", [])]
    if compare_sets:
        out.append(compare_sets_section(figs, [(os.path.basename(rep["set"]), cset)] + compare_sets, ref))
    if compare:
        out.append("<h2>Coefficient sets compared</h2>")
        for name in turn_figures(figs, compare, L, "compare", "Turning circles of different coefficient sets"):
            out.append(figs.img(name))
    if zig:
        out.append("<h2>Zig-zag</h2>")
        out.append(figs.img(zigzag_figure(figs, zig)))
    if unc:
        out.append(uncertainty_section(figs, unc, L))
    out.append("<h2>Coefficients</h2>")
    if ref:
        out.append(f"<p>Reference: {html.escape(rep['reference_set'])}, moved to this set's length and origin. "
                   "Difference = (value − reference) / |reference|.</p>")
    out.append(coefficient_section(cset, ref, fits))
    if captive and fits:
        out.append("<h2>Fits</h2>")
        for name in fit_figures(figs, captive, fits, L):
            out.append(figs.img(name))
    out.append("</body></html>")
    page = figs.html("\n".join(out))
    with open(os.path.join(folder, "report.html.tmp"), "w") as f:
        f.write(page)
    os.replace(os.path.join(folder, "report.html.tmp"), os.path.join(folder, "report.html"))
    with open(os.path.join(folder, "figures", "manifest.json"), "w") as f:
        json.dump(figs.manifest, f, indent=2)
    print(f"report: {os.path.join(folder, 'report.html')} ({len(figs.manifest)} figures in "
          f"{os.path.join(folder, 'figures')})")


if __name__ == "__main__":
    main()
