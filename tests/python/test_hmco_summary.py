"""hmco.summary as a labelled Dataset: its coordinates, its intervals (hmco.cell_summary's docstring),
cells without data, and what a Dataset must do (select by a sweep value, group, save and read back).
The numbers themselves are held equal to `hmco summarize` by test_stats_agree.py."""
import math
import os
import sys

import numpy as np
import pytest

pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")
sps = pytest.importorskip("scipy.stats")

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import xarray as xr  # noqa: E402

import hmco  # noqa: E402
import hmco_testfiles  # noqa: E402
from hmco import stats  # noqa: E402


@pytest.fixture(scope="module")
def joy():
    return hmco.load(hmco_testfiles.golden("joystick_tiny"))


# ------------------------------------------------------------------------------------------------
# The order-statistic interval of the median.

def test_median_ci_is_the_widest_order_statistic_pair_within_alpha():
    for n in range(1, 60):
        x = np.arange(n, dtype=float)[::-1] * 1.5  # unsorted input
        lo, hi = hmco.median_ci(x)
        tail = [sps.binom.cdf(j, n, 0.5) for j in range(n)]
        ok = [j for j in range(n) if tail[j] <= 0.025]
        if not ok:  # n < 6: even [min, max] covers less than 95%
            assert n < 6 and math.isnan(lo) and math.isnan(hi)
            continue
        j = max(ok)
        assert (lo, hi) == (1.5 * j, 1.5 * (n - 1 - j)), n
        assert 1 - 2 * tail[j] >= 0.95 and (j + 1 >= n or 1 - 2 * tail[j + 1] < 0.95)
    assert all(map(math.isnan, hmco.median_ci([np.nan, np.inf])))  # no finite values
    lo, hi = hmco.median_ci(np.arange(20.0), level=0.5)  # a lower level: a narrower interval
    assert 4 < lo < hi < 15


def test_median_ci_covers_the_median_of_a_skewed_distribution():
    rng = np.random.default_rng(7)
    true = math.log(2)  # the median of Exp(1)
    hits = [lo <= true <= hi for lo, hi in (hmco.median_ci(rng.exponential(size=12)) for _ in range(2000))]
    assert np.mean(hits) >= 0.95 - 3 * math.sqrt(0.05 * 0.95 / 2000)  # coverage ≥ level, up to 3 SE


# ------------------------------------------------------------------------------------------------
# The Dataset.

def test_summary_is_a_dataset_over_cell_with_the_sweep_as_coordinates(joy):
    s = hmco.summary(joy)
    assert isinstance(s, xr.Dataset) and s.sizes == {"cell": 2, "param": 1}
    assert s["cell"].values.tolist() == [0, 1] and s["start"].dims == ("cell",)
    assert s["param_name"].values.tolist() == ["machine.theta"] and s["param_units"].values.tolist() == ["deg"]
    fixed = s.where(s["start"] == "fixed", drop=True)
    assert fixed.sizes["cell"] == 1 and float(fixed["runs"][0]) == 8
    assert s.swap_dims(cell="start").sel(start="random")["within_n"] == 8
    # every located quantity carries the same fields
    for x in ("theta_final", "error", "settle_updates", "settle_episodes", "error_deg"):
        assert {f"{x}_{f}" for f in stats.LOCATED} <= set(s.data_vars), x
    assert s.attrs["confidence"] == 0.95 and "Wilson" in s.attrs["intervals"]
    assert s.attrs["settle_angle_tol_deg"] == stats.ANGLE_TOL_DEG


def test_intervals_are_the_ones_the_docstring_names(joy):
    s = hmco.summary(joy, level=0.9)
    kept = stats.kept_runs(joy)
    cells = joy["cell"].values
    for c in range(2):
        x = np.degrees(joy["theta_final"].values[(cells == c) & kept, 0])
        row = s.isel(cell=c, param=0)
        lo, hi = sps.t.interval(0.9, x.size - 1, loc=x.mean(), scale=sps.sem(x))
        np.testing.assert_allclose([row["theta_final_ci_low"], row["theta_final_ci_high"]], [lo, hi], rtol=1e-9)
        assert (row["theta_final_median_ci_low"], row["theta_final_median_ci_high"]) == hmco.median_ci(x, level=0.9)
        p, wl, wh = hmco.wilson(int(row["within_hits"]), int(row["within_n"]), level=0.9)
        assert (row["within_share"], row["within_low"], row["within_high"]) == (p, wl, wh)
    assert s.attrs["confidence"] == 0.9


def test_a_cell_without_kept_runs_has_counts_and_nan(tmp_path):
    def mutate(f):
        for run in range(8, 16):
            f["status"][run] = 3  # diverged
        hmco_testfiles.make_pending(f, 3)
    s = hmco.summary(hmco.load(hmco_testfiles.variant(hmco_testfiles.golden("joystick_tiny"), tmp_path / "d.h5",
                                                      mutate)))
    c1 = s.isel(cell=1)
    assert (c1["runs"], c1["diverged"], c1["theta_final_n"].item(), c1["error_n"], c1["within_n"]) == (8, 8, 0, 0, 0)
    for v in ("theta_final_mean", "theta_final_median_ci_low", "error_median", "within_share", "winding_0",
              "settle_updates_median", "within_2deg_share"):
        assert np.isnan(c1[v]).all(), v
    assert (s["pending"].values.tolist(), s["runs"].values.tolist()) == ([1, 0], [8, 8])  # pending run in cell 0
    assert s["theta_final_n"].values[0, 0] == 7


def test_a_file_without_any_kept_run(tmp_path):
    def mutate(f):
        for run in range(16):
            f["status"][run] = 3
    s = hmco.summary(hmco.load(hmco_testfiles.variant(hmco_testfiles.golden("joystick_tiny"), tmp_path / "n.h5",
                                                      mutate)))
    assert s["runs"].values.tolist() == s["diverged"].values.tolist() == [8, 8]
    assert (s["theta_final_n"] == 0).all() and (s["within_n"] == 0).all() and (s["settle_updates_n"] == 0).all()
    assert np.isnan(s["theta_final_median"]).all() and np.isnan(s["winding_0"]).all()

def test_every_file_variable_over_cell_is_a_coordinate(joy):
    # Design factors and design_point of a [design] study are variables over cell (DESIGN_CONTRACT):
    # the summary carries them like a sweep axis.
    ds = joy.assign(alpha0=("cell", [0.5, 0.9]), design_point=("cell", np.array([0, 1], dtype=np.int32)))
    s = hmco.summary(ds)
    assert s["alpha0"].dims == ("cell",) and s["alpha0"].values.tolist() == [0.5, 0.9]
    assert s["design_point"].values.tolist() == [0, 1] and "alpha0" in s.coords
    assert s.groupby("alpha0").mean()["runs"].values.tolist() == [8.0, 8.0]


def test_a_custom_settle_tolerance_names_no_default_band(joy):
    s = hmco.summary(joy, tol=1.0)
    assert "settle_angle_tol_deg" not in s.attrs
    assert (s["settle_updates_median"] <= hmco.summary(joy)["settle_updates_median"]).all()  # wider band


def test_the_summary_saves_and_reads_back(joy, tmp_path):
    s = hmco.summary(joy)
    path = tmp_path / "summary.nc"
    s.to_netcdf(path, engine="h5netcdf")
    back = xr.open_dataset(path, engine="h5netcdf").load()
    xr.testing.assert_identical(back.drop_vars(["optimum", "start", "param_name", "param_units"]),
                                s.drop_vars(["optimum", "start", "param_name", "param_units"]))
    for v in ("optimum", "start", "param_name", "param_units"):
        assert back[v].values.astype(str).tolist() == s[v].values.astype(str).tolist()


def test_cell_table_is_the_summary(joy):
    xr.testing.assert_identical(hmco.cell_table(joy), hmco.summary(joy))
