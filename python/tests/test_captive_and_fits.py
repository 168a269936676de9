"""Captive tests, the database and the fits through the Python API."""
import math

import numpy as np
import pytest

import manta


@pytest.fixture(scope="module")
def aff8(request):
    import os
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return manta.read_vehicle(os.path.join(root, "data", "geometry", "suboff_aff8.toml"))


def test_conditions_take_degrees_and_hold_radians():
    c = manta.Condition("drift", speed=3.0, drift_deg=10)
    assert c.test == "drift" and c.drift == pytest.approx(math.radians(10), rel=1e-15)
    u, v, w = c.velocity()
    assert v == pytest.approx(-3.0 * math.sin(math.radians(10)), rel=1e-14)  # v' = -beta convention
    arm = manta.Condition("arm_yaw", speed=3.0, arm_radius_m=10)
    assert arm.rotation()[2] == pytest.approx(0.3, rel=1e-14)
    with pytest.raises(ValueError, match="unknown captive test"):
        manta.Condition("spin")
    assert set(manta.captive_tests) >= {"straight", "drift", "arm_yaw", "rudder", "stern_planes"}


def test_matrix_through_the_database_is_served_the_second_time(aff8, tmp_path):
    solver = manta.PanelSolver(aff8, panels=1200)
    matrix = [c for c in manta.seed_matrix() if c.test in ("straight", "drift")]
    seen = []
    first = solver.run_matrix(matrix, database=tmp_path / "m.db", csv=tmp_path / "c.csv",
                              progress=lambda level, text, done, total: seen.append((level, done, total)))
    assert first.computed == len(matrix) and first.served == 0 and first.failures == []
    assert [s for s in seen if s[0] == "progress"][-1] == ("progress", len(matrix), len(matrix))
    second = solver.run_matrix(matrix, database=tmp_path / "m.db")
    assert second.served == len(matrix) and second.computed == 0
    a, b = first.table().arrays(), second.table().arrays()
    assert a["prime"].shape == (len(matrix), 6)
    assert np.array_equal(a["prime"], b["prime"])
    # The CSV the batch wrote reads back to the same runs.
    csv = manta.read_captive_csv(tmp_path / "c.csv")
    assert np.allclose(csv.arrays()["prime"], a["prime"], rtol=1e-8, atol=1e-12)
    # Other settings are another campaign: nothing served.
    other = manta.PanelSolver(aff8, manta.PanelOptions(without=["tail-wake"]), panels=1200)
    assert other.run_matrix(matrix[:2], database=tmp_path / "m.db").served == 0
    # Drift is odd in Y' and N' (mirror symmetry of the vehicle).
    drift = a["drift"]
    for k in (1, 5):
        for i in np.nonzero(drift > 0)[0]:
            j = int(np.argmin(np.abs(drift + drift[i])))
            assert a["prime"][i, k] == pytest.approx(-a["prime"][j, k], rel=1e-6, abs=1e-12)


def test_fits_carry_standard_errors_and_covariance(aff8):
    solver = manta.PanelSolver(aff8, panels=1200)
    batch = solver.run_matrix([c for c in manta.seed_matrix() if c.test in ("straight", "drift")])
    fitted = {f.name: f for f in manta.fit(batch.table("aff8"), aff8.reference["length"])}
    yv = fitted["Yv"]
    assert yv.value < 0 and yv.points == 15 and yv.r_squared > 0.999
    assert yv.covariance["Yv"] == pytest.approx(yv.stderr ** 2, rel=1e-12)
    assert yv.covariance["Yv|v|"] == pytest.approx(fitted["Yv|v|"].covariance["Yv"], rel=1e-12)
    # A general fit recovers known parameters within their standard errors.
    rng = np.random.default_rng(3)
    x = np.linspace(-1, 1, 41)
    y = 2.0 * x - 0.5 * x * np.abs(x) + rng.normal(0, 1e-3, x.size)
    f = manta.fit_linear(["a", "b"], [list(x), list(x * np.abs(x))], list(y))
    assert f["covariance"].shape == (2, 2)
    assert abs(f["value"][0] - 2.0) < 4 * f["stderr"][0]
    assert abs(f["value"][1] + 0.5) < 4 * f["stderr"][1]
    assert f["stderr"][0] == pytest.approx(math.sqrt(f["covariance"][0, 0]), rel=1e-12)
