"""Maneuvers, free simulation under Python controllers, stability, and the whole pipeline through
the Python API, each checked against the command line's outputs or an independent result."""
import json
import math
import os
import subprocess

import numpy as np
import pytest

import manta

U = 3.3439  # Roddy's test speed [m/s]


def test_turning_circle_equals_the_command_line(suboff_set, cli, root, tmp_path):
    model = manta.VehicleModel(suboff_set)
    r = manta.turning_circle(model, 20, speed=U)
    assert r["ok"]
    subprocess.run([cli, "turn", os.path.join(root, "data", "vehicles", "suboff_roddy1990.json"), "--speed", str(U),
                    "--rudder", "20", "--out", str(tmp_path)], check=True, capture_output=True)
    metrics = json.load(open(tmp_path / "turning_circle.json"))["metrics"]
    assert r["metrics"] == metrics
    ts = r["time_series"]
    assert ts["t"].shape == ts["x0"].shape == (1201,) and ts["state"].shape == (1201, 15)
    # SI in Python (the CSV has degrees): ψ in radians, δr at the commanded 20°.
    assert ts["dr"][-1] == pytest.approx(math.radians(20), rel=1e-6)
    assert abs(ts["psi"][-1]) > 2 * math.pi
    csv = np.genfromtxt(tmp_path / "turning_circle.csv", delimiter=",", names=True)
    assert np.allclose(csv["x0_m"], ts["x0"], atol=1e-6)
    assert np.allclose(csv["psi_deg"], np.degrees(ts["psi"]), atol=1e-5)


def test_small_rudder_turn_follows_the_linear_steady_turn(root):
    # Spec §4.1: r'/δr of the linearised sway-yaw equations. The NPS AUV II is directionally stable
    # (G_h = 0.81), so a 1° turn is nearly linear (SUBOFF with Roddy's set is not: G_h < 0).
    nps = manta.read_set(os.path.join(root, "data", "vehicles", "nps_auv2.json"))
    h = manta.stability(nps)["horizontal"]
    assert h["G_h"] > 0
    r = manta.turning_circle(nps, 1, duration=900)["metrics"]
    assert r["steady"]
    linear = h["linear_turn_r_prime_per_rad"] * math.radians(1)
    assert r["steady_yaw_rate_prime"] == pytest.approx(linear, rel=0.02)


def test_zigzag_spiral_pullout_and_stability(suboff_set):
    z = manta.zigzag(suboff_set, 20, 20, speed=U, sample=0.1, duration=200)
    assert z["ok"] and len(z["metrics"]["overshoot_angles_deg"]) >= 2
    assert all(a > 0 for a in z["metrics"]["overshoot_angles_deg"])
    p = manta.pullout(suboff_set, 20, 200, 200, speed=U)
    plus, minus = p["time_series"]
    assert plus["r"][-1] * minus["r"][-1] <= 0 or abs(plus["r"][-1]) < 1e-3
    s = manta.spiral(suboff_set, 10, 5, 120, speed=U)
    assert s["ok"]
    st = manta.stability(suboff_set, U)
    assert st["eigenvalues"].dtype == complex and len(st["eigenvalues"]) == 8
    assert st["A"].shape == (8, 8)
    assert np.allclose(np.sort_complex(np.linalg.eigvals(st["A"])), np.sort_complex(st["eigenvalues"]), rtol=1e-8)
    assert "G_h" in st["summary"]


def test_python_controllers_reproduce_the_turning_circle(suboff_set):
    model = manta.VehicleModel(suboff_set)
    ref = manta.turning_circle(model, 20, speed=U, duration=300, depth_keeping=False)["time_series"]
    command = {"rudder": math.radians(20)}
    for mode in ("law", "sampled"):
        calls = []

        def controller(t, x):
            calls.append(t)
            return command

        r = manta.simulate(model, controller, 300, mode=mode, speed=U)
        ts = r["time_series"]
        assert r["ok"] and ts["t"][-1] == pytest.approx(300)
        assert np.allclose(ts["t"], ref["t"])
        for k in ("x0", "y0", "psi", "u", "r"):
            assert np.allclose(ts[k], ref[k], rtol=1e-4, atol=1e-3 * max(1, np.max(np.abs(ref[k])))), (mode, k)
        assert len(calls) > (600 if mode == "law" else 599)
    # A feedback law: a heading keeper holds ψ at 30° after a step, within a degree.
    def heading(t, x):
        return {"rudder": float(np.clip(-2.0 * (math.radians(30) - x[11]) + 4.0 * x[5], -0.4, 0.4))}

    h = manta.simulate(model, heading, 200, speed=U)["time_series"]
    assert math.degrees(h["psi"][-1]) == pytest.approx(30, abs=1.0)
    # An error in the controller stops the run and is raised.
    with pytest.raises(ZeroDivisionError):
        manta.simulate(model, lambda t, x: {"rudder": 1 / 0}, 10, mode="law")
    with pytest.raises(ValueError, match="unknown command"):
        manta.simulate(model, lambda t, x: {"rudr": 0.1}, 10)


def test_pipeline_on_a_vehicle_file(root, cli, tmp_path):
    vehicle = os.path.join(root, "data", "geometry", "suboff_aff8.toml")
    levels = {}
    s = manta.run(vehicle, out=tmp_path / "py", panels=1200,
                  progress=lambda level, text, done, total: levels.__setitem__(level, levels.get(level, 0) + 1))
    n = len(manta.embedded_matrix(4.261))
    assert s.batch.computed == n and s.batch.served == 0 and s.maneuvers_ok
    assert levels["progress"] == n and levels["info"] > 0
    assert os.path.exists(s.set_file) and s.set["Yv"] < 0
    # The command line with the same settings makes the same set.
    subprocess.run([cli, "run", vehicle, "--panels", "1200", "--out", str(tmp_path / "cli")], check=True,
                   capture_output=True)
    assert manta.read_set(tmp_path / "cli" / "set.json").coefficients == s.set.coefficients
    again = manta.run(vehicle, out=tmp_path / "py", panels=1200)
    assert again.batch.served == n
    rep = manta.report(s.set_file, tmp_path / "report", rudders_deg=[20], render=False)
    manifest = json.load(open(rep["manifest"]))
    assert rep["ok"] and manifest["turns"][0]["label"] == "δr = 20°"


def test_identify_gives_back_a_perturbed_coefficient_from_a_turn(cli, root, tmp_path):
    # A manta turn's time series is a trial file; from a start with Nr 30 % off (no priors), the
    # identification gives NPS AUV II's Nr back (noise-free record: to well inside its standard error).
    nps_file = os.path.join(root, "data", "vehicles", "nps_auv2.json")
    subprocess.run([cli, "turn", nps_file, "--rudder", "15", "--duration", "40", "--sample", "0.1",
                    "--out", str(tmp_path / "turn")], check=True, capture_output=True)
    start = json.load(open(nps_file))
    true_nr = start["coefficients"]["Nr"]["value"]
    start["coefficients"]["Nr"]["value"] = 1.3 * true_nr
    json.dump(start, open(tmp_path / "start.json", "w"))
    sigma = {"psi_deg": 0.1, "r_deg_s": 0.05, "v_m_s": 0.01, "u_m_s": 0.01}
    r = manta.identify(tmp_path / "start.json", [tmp_path / "turn" / "turning_circle.csv"], ["Nr"],
                       tmp_path / "out", sigma=sigma, channels=list(sigma), priors=False, suggest=False)
    (nr,) = r["coefficients"]
    assert nr["key"] == "Nr" and nr["initial"] == pytest.approx(1.3 * true_nr)
    # The CSV's 6 decimals and linear rudder between samples: close to, not exactly, the truth.
    assert nr["estimate"] == pytest.approx(true_nr, rel=2e-3)
    assert r["covariance"].shape == (1, 1) and r["correlation"][0, 0] == pytest.approx(1.0)
    assert json.load(open(r["set_file"]))["coefficients"]["Nr"]["value"] == pytest.approx(nr["estimate"])
    with pytest.raises(ValueError, match="loss must be"):
        manta.identify(tmp_path / "start.json", [tmp_path / "turn" / "turning_circle.csv"], ["Nr"],
                       tmp_path / "out2", sigma=sigma, channels=list(sigma), loss="l1")
