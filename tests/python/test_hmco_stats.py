"""hmco statistics against numpy computed by hand on the golden files."""
import math
import os
import sys

import numpy as np
import pytest

pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")
sps = pytest.importorskip("scipy.stats")

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "analysis", "python"))
import hmco  # noqa: E402
from hmco import stats  # noqa: E402
from hmco.scenarios import seesaw as seesaw_stats  # noqa: E402

GOLDEN = os.path.join(REPO, "data", "golden")


@pytest.fixture(scope="module")
def joy():
    return hmco.load(os.path.join(GOLDEN, "joystick_tiny.h5"))


@pytest.fixture(scope="module")
def seesaw():
    return hmco.load(os.path.join(GOLDEN, "seesaw_tiny.h5"))


def test_wrap_and_winding():
    x = np.array([-540.0, -180.0, -179.0, 0.0, 180.0, 181.0, 360.0, 370.0, 719.0])
    np.testing.assert_allclose(hmco.wrap_deg(x), [180, 180, -179, 0, 180, -179, 0, 10, -1])
    assert hmco.winding(np.radians(10 - 360.0), np.radians(10.0)) == -1
    assert hmco.winding(np.radians(10 + 2 * 360.0 + 5), np.radians(10.0)) == 2
    assert hmco.winding(np.radians(9.0), np.radians(10.0)) == 0


def test_wilson_known_values():
    # Wilson score interval for 8/10 at z = 1.96 (textbook value [0.490, 0.943]).
    p, lo, hi = hmco.wilson(8, 10)
    assert p == 0.8 and abs(lo - 0.4902) < 1e-3 and abs(hi - 0.9433) < 1e-3
    p, lo, hi = hmco.wilson(0, 8)
    assert p == 0 and lo == 0 and abs(hi - 0.3244) < 1e-3
    assert all(math.isnan(v) for v in hmco.wilson(0, 0))


def test_t_mean_ci_matches_scipy():
    x = np.array([1.0, 2.0, 4.0, 7.0, np.nan])
    m, lo, hi = hmco.t_mean_ci(x)
    f = x[:4]
    half = sps.t.ppf(0.975, 3) * f.std(ddof=1) / 2.0
    assert m == f.mean()
    np.testing.assert_allclose([lo, hi], [f.mean() - half, f.mean() + half])


def test_bootstrap_median_ci_by_hand():
    x = np.arange(25.0)
    med, lo, hi = hmco.bootstrap_median_ci(x, B=500, seed=3)
    rng = np.random.default_rng(3)
    meds = np.median(x[rng.integers(0, 25, size=(500, 25))], axis=1)
    assert med == 12.0
    np.testing.assert_allclose([lo, hi], np.quantile(meds, [0.025, 0.975]))
    assert lo < med < hi


def test_settle_by_hand(joy):
    su, se = hmco.settle(joy)
    theta = joy["theta"].values[:, :, 0]
    final = joy["theta_final"].values[:, 0]
    n = joy["n_updates"].values
    eps = joy["n_loop_episodes"].values
    tol = math.radians(2.0)
    for r in range(joy.sizes["run"]):
        u_star = 0
        for u in range(n[r] + 1):
            if abs(theta[r, u] - final[r]) > tol:
                u_star = u + 1
        assert su[r] == u_star
        assert se[r] == np.nansum(eps[r, 1:u_star + 1])
    assert (su > 0).all()  # every run moved away from θ0 = 0 towards β = 10°


def test_settle_custom_tolerance(joy):
    su_big, _ = hmco.settle(joy, tol=100.0)  # everything within 100 rad: settled from the start
    assert (su_big == 0).all()
    su_small, _ = hmco.settle(joy, tol=1e-12)
    np.testing.assert_array_equal(su_small, joy["n_updates"].values)  # only the last row is "final"


def test_seesaw_settle_tolerance_and_anchor(seesaw):
    tol = stats.default_settle_tol(seesaw)
    np.testing.assert_allclose(tol[:, 0], 0.05 * np.abs(seesaw["theta_final"].values[:, 0]) + 0.1)
    kd_star = hmco.critical_kd(seesaw)
    np.testing.assert_allclose(kd_star, 2 * math.sqrt(10.0) - 0.0)  # engine/MODEL.md §6.2: 6.3246 for k_ph = 10
    kp, kd = seesaw_stats.seesaw_gains(seesaw)
    np.testing.assert_allclose(kp, 10.0)
    np.testing.assert_allclose(kd, seesaw["theta_final"].values[:, 0])


def test_rollout_semi_implicit_euler():
    t, phi = hmco.rollout(10.0, 2.0, J=2.0, phi0=0.5, dt=0.1, steps=3)
    p, w, expect = 0.5, 0.0, [0.5]
    for _ in range(3):
        u = -10.0 * p - 2.0 * w
        w = w + 0.1 * u / 2.0
        p = p + 0.1 * w
        expect.append(p)
    np.testing.assert_allclose(phi, expect)
    np.testing.assert_allclose(t, [0, 0.1, 0.2, 0.3])
    # Critically damped (ζ = 1) does not overshoot; ζ = 0.2 does.
    _, phi_c = hmco.rollout(10.0, 2 * math.sqrt(10.0), steps=600)
    _, phi_u = hmco.rollout(10.0, 0.4 * math.sqrt(10.0), steps=600)
    assert not seesaw_stats.oscillates(phi_c) and seesaw_stats.oscillates(phi_u)


def test_summary_by_hand(joy):
    s = hmco.summary(joy)
    assert s["start"].values.tolist() == ["fixed", "random"] and s["start"].dims == ("cell",)
    cells = joy["cell"].values
    theta = joy["theta_final"].values[:, 0]
    su, se = hmco.settle(joy)
    labels = hmco.status_labels(joy).values()
    for c in range(2):
        m = cells == c
        row = s.isel(cell=c, param=0)
        assert row["runs"] == m.sum() == sum(row[label] for label in labels)
        x = np.degrees(theta[m])
        np.testing.assert_allclose(row["theta_final_mean"], x.mean())
        np.testing.assert_allclose(row["theta_final_median"], np.median(x))
        np.testing.assert_allclose([row["theta_final_q1"], row["theta_final_q3"]], np.quantile(x, [0.25, 0.75]))
        np.testing.assert_allclose(row["theta_final_iqr"], np.subtract(*np.quantile(x, [0.75, 0.25])))
        lo, hi = sps.t.interval(0.95, m.sum() - 1, loc=x.mean(), scale=sps.sem(x))
        np.testing.assert_allclose([row["theta_final_ci_low"], row["theta_final_ci_high"]], [lo, hi], rtol=1e-9)
        # 8 runs: the 95% order-statistic interval of the median is [x_(1), x_(8)] (P(Bin(8, ½) = 0) = 0.4%).
        assert (row["theta_final_median_ci_low"], row["theta_final_median_ci_high"]) == (x.min(), x.max())
        err = (np.degrees(theta[m]) - 10 + 180) % 360 - 180
        k = np.round((theta[m] - math.radians(10)) / (2 * math.pi))
        np.testing.assert_allclose(row["error_deg_median"], np.median(err))
        within = int((np.abs(err) <= 2).sum())
        share = (row["within_2deg_share"], row["within_2deg_low"], row["within_2deg_high"])
        assert share == hmco.wilson(within, m.sum())
        assert row["winding_nonzero"] == (k != 0).sum()
        winding = (row["winding_0"], row["winding_plus_1"], row["winding_minus_1"])
        assert winding == tuple((k == v).sum() for v in (0, 1, -1))
        np.testing.assert_allclose(row["settle_episodes_median"], np.median(se[m]))
        np.testing.assert_allclose([row["settle_updates_q1"], row["settle_updates_q3"]],
                                   np.quantile(su[m], [0.25, 0.75]))
