"""Coefficient sets and vehicles through the Python API: round trips, conversions against the
prime system's scaling, errors with the command line's messages, meshes against exact volumes
and the panel solver's added mass against Lamb's prolate-spheroid coefficients."""
import json
import math
import os
import subprocess

import numpy as np
import pytest

import manta


def test_set_reads_edits_and_round_trips(suboff_set, tmp_path):
    s = suboff_set
    assert "Yv" in s and "Nothing" not in s
    assert s["Yv"] == pytest.approx(-0.027834, abs=0)
    assert s.reference["length"] == 4.261 and s.reference["length_name"] == "L_BP"
    with pytest.raises(KeyError):
        s["Nothing"]
    t = s.copy()
    t["Yv"] = -0.03
    assert t["Yv"] == -0.03 and s["Yv"] == -0.027834  # a copy, not a view
    t.save(tmp_path / "t.json")
    back = manta.read_set(tmp_path / "t.json")
    assert back.coefficients == t.coefficients
    assert manta.CoefficientSet.from_json(t.to_json()).coefficients == t.coefficients


def test_length_conversion_follows_the_prime_system(suboff_set):
    # Y'v = Yv / (rho/2 L^2 U): on a length L2 the value scales by (L1/L2)^2; N'r = Nr / (rho/2 L^4 U)
    # by (L1/L2)^4; Y'dr (force per angle) by (L1/L2)^2.
    s, L1, L2 = suboff_set, 4.261, 4.356
    c = s.with_length(L2, "L_OA")
    assert c.reference["length"] == L2
    assert c["Yv"] == pytest.approx(s["Yv"] * (L1 / L2) ** 2, rel=1e-12)
    assert c["Nr"] == pytest.approx(s["Nr"] * (L1 / L2) ** 4, rel=1e-12)
    assert c["Ydr"] == pytest.approx(s["Ydr"] * (L1 / L2) ** 2, rel=1e-12)
    # Compared on the first set's length, a set and its converted copy are the same set.
    for key, (value, ref, diff) in s.compare(c).items():
        assert diff == pytest.approx(0, abs=1e-12) or value == ref == 0, key


def test_bad_input_raises_with_the_command_lines_message(root, cli):
    bad = os.path.join(root, "tests", "app", "bad_input", "unknown_key.json")
    with pytest.raises(manta.InputError) as e:
        manta.read_set(bad)
    assert isinstance(e.value, ValueError)
    assert str(e.value).startswith(bad + ": ")
    out = subprocess.run([cli, "stability", bad], capture_output=True, text=True)
    assert out.returncode == 2
    assert out.stderr.strip() == "error: " + str(e.value)
    with pytest.raises(manta.InputError, match=r"^vehicle.toml: hull: spheroid: need length >= diameter > 0"):
        manta.vehicle_from_toml('[hull]\ntype = "spheroid"\nlength = 1\ndiameter = -1\n')


SPHEROID = """
[vehicle]
name = "spheroid 5:1"
[hull]
type = "spheroid"
length = 5.0
diameter = 1.0
[reference]
rho = 1000.0
length = 5.0
origin_aft_of_nose = 2.5
"""


def lamb_k(a_over_b):
    """Lamb's added-mass coefficients k1 (axial), k2 (lateral) of a prolate spheroid."""
    e = math.sqrt(1 - 1 / a_over_b ** 2)
    log = math.log((1 + e) / (1 - e))
    alpha0 = 2 * (1 - e * e) / e ** 3 * (0.5 * log - e)
    beta0 = 1 / e ** 2 - (1 - e * e) / (2 * e ** 3) * log
    return alpha0 / (2 - alpha0), beta0 / (2 - beta0)


def test_vehicle_from_parameters_meshes_and_matches_the_exact_spheroid():
    v = manta.vehicle_from_toml(SPHEROID)
    assert v.name == "spheroid 5:1" and v.appendages == []
    exact = 4 / 3 * math.pi * 2.5 * 0.5 ** 2
    assert v.hull_integrals()["volume"] == pytest.approx(exact, rel=1e-6)
    mesh = v.mesh(2000)
    assert mesh.vertices.shape[1] == 3 and mesh.panels.shape[1] == 4
    assert abs(len(mesh) - 2000) < 300
    h = mesh.hydrostatics()
    assert h["volume"] == pytest.approx(exact, rel=0.01)  # flat panels: a little inside the surface
    assert h["centre_of_buoyancy"][0] == pytest.approx(-2.5, abs=1e-6)
    assert mesh.quality()["open_edges"] == 0
    sections = v.sections(50)
    assert np.sum(sections["ds"]) == pytest.approx(5.0, rel=1e-12)
    assert np.max(sections["h"]) == pytest.approx(1.0, rel=1e-3)


def test_panel_added_mass_matches_lamb():
    v = manta.vehicle_from_toml(SPHEROID)
    solver = manta.PanelSolver(v, panels=2400)
    M = solver.added_mass()
    k1, k2 = lamb_k(5.0)
    rho_v = 1000.0 * 4 / 3 * math.pi * 2.5 * 0.5 ** 2
    assert M.shape == (6, 6)
    assert M[0, 0] / rho_v == pytest.approx(k1, rel=0.05)
    assert M[1, 1] / rho_v == pytest.approx(k2, rel=0.03)
    assert M[2, 2] / rho_v == pytest.approx(k2, rel=0.03)
    assert np.allclose(M, M.T, atol=1e-6 * np.max(np.abs(M)))
