"""hmco.complexity_fit: the one cost fit T ∝ K^b · H^c that the report's complexity claim and
benches/summarize_results.py both quote, checked on synthetic timings with known exponents."""
import importlib.util
import math
import os
import sys

import numpy as np
import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "analysis", "python"))
from hmco import complexity_fit as cf  # noqa: E402

GRID = [(K, H) for K in (10, 30, 100, 300, 1000) for H in (1, 4, 16, 64, 256, 1024)]


def timings(b, c, noise=0.0, seed=0, a=-13.0, grid=GRID):
    """(K, H, T) with log T = a + b log K + c log H + N(0, noise²)."""
    rng = np.random.default_rng(seed)
    return [(K, H, math.exp(a + b * math.log(K) + c * math.log(H) + noise * rng.standard_normal()))
            for K, H in grid]


def test_exact_power_law_is_recovered():
    fit = cf.fit_power_law(timings(0.9, 0.3))
    np.testing.assert_allclose(fit.coef, (-13.0, 0.9, 0.3), rtol=0, atol=1e-12)
    assert fit.n == 30 and fit.r2 == pytest.approx(1.0, abs=1e-12)
    assert max(fit.se) < 1e-12


def test_noisy_exponents_within_their_standard_errors():
    fit = cf.fit_power_law(timings(0.9, 0.3, noise=0.2, seed=3))
    assert abs(fit.b - 0.9) <= 3 * fit.se[1] and abs(fit.c - 0.3) <= 3 * fit.se[2]
    assert 0 < fit.se[1] < 0.1 and 0 < fit.se[2] < 0.1


def test_standard_errors_are_calibrated():
    # The 95% t intervals b ± t·se must cover the true exponent in about 95% of noisy fits.
    from scipy import stats as sps

    t = sps.t.ppf(0.975, len(GRID) - 3)
    hits_b = hits_c = 0
    trials = 400
    for seed in range(trials):
        fit = cf.fit_power_law(timings(0.9, 0.3, noise=0.25, seed=seed))
        hits_b += abs(fit.b - 0.9) <= t * fit.se[1]
        hits_c += abs(fit.c - 0.3) <= t * fit.se[2]
    assert 0.91 <= hits_b / trials <= 0.99 and 0.91 <= hits_c / trials <= 0.99


def test_thesis_regime_is_k_above_h():
    pts = timings(1.0, 0.0)
    assert all(K > H for K, H, _ in cf.k_above_h(pts)) and len(cf.k_above_h(pts)) == 19
    fit = cf.fit_thesis_regime(pts)
    assert fit.n == 19 and abs(fit.c) < 1e-12


def test_underdetermined_fits():
    assert cf.fit_power_law([]) is None
    assert cf.fit_power_law(timings(1, 0)[:2]) is None
    assert cf.fit_power_law(timings(1, 0, grid=[(10, 1), (10, 4), (10, 16)])) is None  # K not varied
    three = cf.fit_power_law(timings(1, 0.5, grid=[(10, 1), (100, 1), (10, 4)]))
    assert three.coef[1] == pytest.approx(1.0) and all(math.isnan(s) for s in three.se)
    assert three.exponents() == "K^1.00 · H^0.50"  # no residual, no ±


def test_exponent_text_is_the_one_rounding():
    fit = cf.PowerLawFit(coef=(-12.9, 0.92450, 0.26045), se=(0.15, 0.0313, 0.0260), r2=0.99, n=19)
    assert fit.exponents() == "K^0.92±0.03 · H^0.26±0.03"
    assert cf.exponent_text(0.925, 0.031) == "0.93±0.03"


def test_cpu_seconds_per_update():
    # bench_policy_update's counter is per wall second; cpu_time / real_time turns it into CPU seconds.
    assert cf.cpu_seconds_per_update({"seconds_per_update": 2e-3, "real_time": 4.0, "cpu_time": 3.0}) == 1.5e-3
    assert cf.cpu_seconds_per_update({"seconds_per_update": 2e-3}) == 2e-3
    assert cf.cpu_seconds_per_update({"real_time": 5.0, "time_unit": "us"}) == pytest.approx(5e-6, rel=1e-15)
    assert cf.cpu_seconds_per_update({"real_time": 5.0, "cpu_time": 2.5, "time_unit": "ms"}) == pytest.approx(2.5e-3, rel=1e-15)
    assert cf.cpu_seconds_per_update({"name": "x"}) is None


def _summarize_results():
    path = os.path.join(REPO, "benches", "summarize_results.py")
    spec = importlib.util.spec_from_file_location("summarize_results", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_benchmark_summary_and_report_use_the_same_fit():
    from hmco import report

    pts = timings(0.93, 0.26, noise=0.1, seed=11)
    fit = cf.fit_power_law(pts)
    summary = _summarize_results().fit_exponents([{"K": K, "H": H, "cpu": T} for K, H, T in pts], "cpu")
    assert (summary["a"], summary["b_K"], summary["c_H"]) == fit.coef
    assert (summary["se_a"], summary["se_b"], summary["se_c"]) == fit.se and summary["r2"] == fit.r2
    assert report.fit_complexity(pts) == fit.coef
    assert math.isnan(_summarize_results().fit_exponents([], "cpu")["b_K"])
