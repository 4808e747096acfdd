"""Noise never decides a verdict (hmco.rules.base): a statistic whose 95% CI straddles its threshold
is undecided, one whose whole CI is on one side is decided; a ranking holds only when the CI of the
ratio or difference excludes equality. Checked on the aggregations themselves and on the golden
files of data/golden changed (hmco_testfiles.variant) so that their CIs straddle or clear a threshold;
cells of different run counts are judged each on its own kept runs."""
import math
import os
import sys

import numpy as np
import pytest

pytest.importorskip("h5py")
pytest.importorskip("xarray")

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(REPO, "analysis", "python"))
sys.path.insert(0, HERE)
import hmco  # noqa: E402
import hmco_testfiles  # noqa: E402
from hmco import report, stats  # noqa: E402
from hmco.rules import base  # noqa: E402
from hmco.rules.base import NOT, PARTLY, REPRODUCED, UNDECIDED, Verdict  # noqa: E402
from hmco.rules.lm_speedup import ratio_verdict  # noqa: E402
from hmco.rules.seesaw_params import value_matches  # noqa: E402

REFERENCE = os.path.join(REPO, "data", "thesis_reference.toml")


def rule_of(claim_id):
    return {c["id"]: c for c in report.load_reference(REFERENCE)}[claim_id]["rule"]


# --- the verdict of a CI against thresholds, and how cell verdicts aggregate -------------------------

@pytest.mark.parametrize("lo, hi, want", [
    (0.90, 0.95, REPRODUCED),   # whole CI ≥ 0.9
    (0.87, 0.95, UNDECIDED),    # straddles 0.9: reproduced or partly
    (0.60, 0.85, PARTLY),       # wholly in [0.5, 0.9)
    (0.40, 0.60, UNDECIDED),    # straddles 0.5
    (0.10, 0.45, NOT),          # wholly below 0.5
    (0.40, 0.95, UNDECIDED),    # straddles both
    (math.nan, math.nan, UNDECIDED),  # no CI (too few runs): anything
])
def test_by_threshold_ci(lo, hi, want):
    v = base.by_threshold_ci(lo, hi, 0.9, 0.5)
    assert v == want
    if lo == 0.40 and hi == 0.95:
        assert (v.weakest, v.strongest) == (NOT, REPRODUCED)
    if lo == 0.87:
        assert (v.weakest, v.strongest) == (PARTLY, REPRODUCED)


def test_over_ci_with_a_band():
    # A band verdict (reproduced inside 3.2 ± 25%, partly above 1 outside it, not at or below 1) is not
    # monotone: a CI across the band's upper edge is undecided between partly and reproduced.
    rule = {"thesis_ratio": 3.2, "rel_tol": 0.25, "faster": "lm", "slower": "sga"}
    assert ratio_verdict(3.1, 2.9, 3.3, rule)[0] == REPRODUCED
    assert ratio_verdict(6.0, 5.0, 7.0, rule)[0] == PARTLY
    assert ratio_verdict(1.6, 1.2, 2.0, rule)[0] == PARTLY
    v = ratio_verdict(3.9, 3.5, 4.4, rule)[0]
    assert v == UNDECIDED and (v.weakest, v.strongest) == (PARTLY, REPRODUCED)
    assert ratio_verdict(0.5, 0.4, 0.6, rule)[0] == NOT


def test_ranking_by_ratio_ci():
    # LM vs SGA: a ratio CI containing 1 cannot rank them, whatever the point value says.
    rule = {"thesis_ratio": 3.2, "rel_tol": 0.25, "faster": "lm", "slower": "sga"}
    v, words = ratio_verdict(3.2, 0.9, 5.0, rule)  # the point value is the thesis' own
    assert v == UNDECIDED and (v.weakest, v.strongest) == (NOT, REPRODUCED)
    assert "contains 1" in words and "indistinguishable at this replicate count" in words
    v, words = ratio_verdict(1.5, 1.1, 2.0, rule)
    assert v == PARTLY and "lies above 1" in words


def test_aggregations_keep_what_the_cis_allow():
    undecided_high = Verdict(PARTLY, REPRODUCED)
    assert base.worst([undecided_high, REPRODUCED]) == UNDECIDED
    assert base.worst([undecided_high, PARTLY]) == PARTLY  # partly either way
    assert base.worst([undecided_high, NOT]) == NOT
    assert base.unanimous([undecided_high, NOT]) == PARTLY  # a reproduced-or-partly and a not: partly
    assert base.unanimous([Verdict(NOT, REPRODUCED), REPRODUCED]) == UNDECIDED
    assert base.unanimous([REPRODUCED, NOT]) == PARTLY
    assert base.combine([True, None]) == UNDECIDED
    assert base.combine([True, False, None]) == PARTLY  # some pass, some fail: partly whatever None is
    assert base.combine([False, False]) == NOT
    nested = base.unanimous([base.unanimous([undecided_high, REPRODUCED]), NOT])
    assert nested == PARTLY  # the span survives nesting (a plain "undecided" would allow not reproduced)


def test_a_plain_undecided_allows_anything():
    assert base.span(UNDECIDED) == (NOT, REPRODUCED) and base.span(PARTLY) == (PARTLY, PARTLY)
    assert base.worst([UNDECIDED, PARTLY]) == UNDECIDED


def test_value_matches_by_the_ci():
    rng = np.random.default_rng(3)
    assert value_matches(16 + rng.normal(0, 0.1, 50), 16.0, 0.25)[0] is True     # CI inside 16 ± 4
    assert value_matches(30 + rng.normal(0, 0.1, 50), 16.0, 0.25)[0] is False    # CI wholly outside
    assert value_matches(np.array([12.0, 16.0, 24.0]), 16.0, 0.25)[0] is None  # contains 16, but wide
    assert value_matches(np.array([16.0]), 16.0, 0.25)[0] is None               # no CI from one run


def test_verdict_names_come_from_one_table():
    assert list(base.VERDICTS) == [REPRODUCED, PARTLY, NOT, UNDECIDED, base.PENDING]
    assert report.UNDECIDED == UNDECIDED and report.VERDICTS is base.VERDICTS
    from hmco import render
    css = render._css()
    for v, (colour, meaning) in base.VERDICTS.items():
        assert f".{v.replace(' ', '-')}{{background:{colour}}}" in css and meaning
    results = [({}, {"verdict": Verdict(PARTLY, REPRODUCED)}), ({}, {"verdict": NOT}), ({}, {"verdict": NOT})]
    assert render.verdict_counts(results) == [(NOT, 2), (UNDECIDED, 1)]


# --- shares: the reach rule on a golden file --------------------------------------------------------

def _joystick(tmp_path, mutate=None, name="joy.h5"):
    good = hmco_testfiles.golden("joystick_tiny")  # β = 10°, start fixed / random, 8 runs each, all within 2°
    return hmco.load(hmco_testfiles.variant(good, tmp_path / name, mutate or (lambda f: None)))


def test_reach_straddling_ci_is_undecided(tmp_path):
    ds = _joystick(tmp_path)
    res = report.RULES["joystick_reach"]([ds], rule_of("joystick_beta10_converges"))
    # 8 of 8 in each cell: the point share 100% ≥ 90%, but the Wilson CI [68%, 100%] straddles 90%.
    assert res["verdict"] == UNDECIDED, res["reason"]
    assert "share 100% [68, 100] straddles 90%: undecided" in res["reason"]
    assert [row[-1] for row in res["table"][1:]] == [UNDECIDED, UNDECIDED]


def test_reach_ci_wholly_above_is_reproduced(tmp_path):
    ds = _joystick(tmp_path)
    res = report.RULES["joystick_reach"]([ds], dict(rule_of("joystick_beta10_converges"), share_reproduced=0.65))
    assert res["verdict"] == REPRODUCED and "share 100% [68, 100] ≥ 65%: reproduced" in res["reason"]


def test_reach_ci_wholly_in_the_middle_band_is_partly_and_below_is_not(tmp_path):
    def away(runs):
        def mutate(f):
            for run in runs:
                hmco_testfiles.set_final(f, run, [math.radians(100.0)])
        return mutate
    # 3 of 8 within in both cells (CI [14%, 69%]); thresholds 0.9 / 0.1 → partly in both.
    ds = _joystick(tmp_path, away([0, 1, 2, 3, 4, 8, 9, 10, 11, 12]), "mid.h5")
    rule = dict(rule_of("joystick_beta10_converges"), share_reproduced=0.9, share_partly=0.1)
    res = report.RULES["joystick_reach"]([ds], rule)
    assert res["verdict"] == PARTLY and "share 38% [14, 69] in [10%, 90%)" in res["reason"]
    # 0 of 8 in cell 0 (CI [0, 32%]) wholly below 50%; cell 1 3 of 8 straddles it: the claim fails
    # in cell 0 whatever cell 1 is.
    ds = _joystick(tmp_path, away([0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]), "low.h5")
    res = report.RULES["joystick_reach"]([ds], rule_of("joystick_beta10_converges"))
    assert [row[-1] for row in res["table"][1:]] == [NOT, UNDECIDED]
    assert res["verdict"] == NOT


def test_reach_ragged_cells_use_their_own_runs(tmp_path):
    # Cell 1 (runs 8–15) with 3 runs not yet written: 5 kept runs, CI [57%, 100%]; cell 0 keeps 8
    # ([68%, 100%]). At 60% cell 0 is reproduced and cell 1 undecided — each by its own run count.
    def mutate(f):
        for run in (13, 14, 15):
            hmco_testfiles.make_pending(f, run)
    ds = _joystick(tmp_path, mutate, "ragged.h5")
    res = report.RULES["joystick_reach"]([ds], dict(rule_of("joystick_beta10_converges"), share_reproduced=0.6,
                                                    share_partly=0.3))
    rows = res["table"][1:]
    assert [r[1] for r in rows] == [8, 5] and [r[3] for r in rows] == ["[68, 100]", "[57, 100]"]
    assert [r[-1] for r in rows] == [REPRODUCED, UNDECIDED] and res["verdict"] == UNDECIDED
    assert stats.wilson(5, 5)[1] == pytest.approx(0.5655, abs=1e-4)


# --- rankings: fixed vs random start, the duo's fastest pair ----------------------------------------

def _shift_returns(delta, cell_runs):
    def mutate(f):
        r = f["return_mean"][()]
        r[list(cell_runs)] += delta
        f["return_mean"][...] = r
    return mutate


def test_start_comparison_with_overlapping_cis_is_undecided(tmp_path):
    ds = _joystick(tmp_path)
    res = report.RULES["joystick_reward_compare"]([ds], rule_of("joystick_beta10_fixed_faster"))
    # fixed 12.4 vs random 12.4: the paired difference's CI contains 0.
    assert res["verdict"] == UNDECIDED
    assert "indistinguishable at this replicate count (8 pairs)" in res["reason"]


@pytest.mark.parametrize("delta, want, words", [(-5.0, REPRODUCED, "the fixed start is ahead"),
                                                (+5.0, NOT, "the random start is ahead instead")])
def test_start_comparison_with_separated_cis_ranks(tmp_path, delta, want, words):
    ds = _joystick(tmp_path, _shift_returns(delta, range(8, 16)))  # the random start's runs
    res = report.RULES["joystick_reward_compare"]([ds], rule_of("joystick_beta10_fixed_faster"))
    assert res["verdict"] == want and words in res["reason"], res["reason"]


EXE = os.environ.get("HMCO_EXE")


@pytest.fixture(scope="module")
def duo8(tmp_path_factory):
    """data/golden/seesaw_duo_tiny.toml with 8 replicates (the golden file's 4 are under the 6 runs a
    median's CI needs): pairs (1,1), (1,2), (2,1), (2,2)."""
    if not EXE:
        pytest.skip("HMCO_EXE not set")
    import subprocess

    out = tmp_path_factory.mktemp("duo") / "duo8.h5"
    subprocess.run([EXE, "run", os.path.join(REPO, "data", "golden", "seesaw_duo_tiny.toml"), "-o", str(out),
                    "--overwrite", "--threads", "1", "-q", "--set", "study.replicates=8"], check=True)
    return str(out)


def _duo(tmp_path, source, scale_pair=None, factor=1.0):
    """The duo file `source` with the loop episodes of one pair's runs scaled by `factor` (its settle
    episodes scale with them)."""
    def mutate(f):
        if scale_pair is None:
            return
        sig = f["sigma"][()][:, 0, :]
        runs = [r for r in range(sig.shape[0]) if tuple(np.round(sig[r], 9)) == scale_pair]
        assert runs
        e = f["n_loop_episodes"][()]
        e[runs] = np.where(e[runs] >= 0, np.round(e[runs] * factor), e[runs])
        f["n_loop_episodes"][...] = e
    return hmco.load(hmco_testfiles.variant(source, tmp_path / "duo.h5", mutate))


def test_duo_fastest_without_cis_is_undecided(tmp_path):
    # The golden file's 4 runs per pair: the point ratios say (1, 2) is fastest, but no ratio has a CI.
    ds = _duo(tmp_path, hmco_testfiles.golden("seesaw_duo_tiny"), (1.0, 1.0), 0.1)
    res = report.RULES["duo"]([ds], rule_of("duo_result"))
    assert res["verdict"] == UNDECIDED and "(no CI: under 6 runs)" in res["reason"], res["reason"]


def test_duo_fastest_with_overlapping_cis_is_undecided(tmp_path, duo8):
    res = report.RULES["duo"]([_duo(tmp_path, duo8)], rule_of("duo_result"))
    assert res["verdict"] == UNDECIDED
    assert "(1, 1) is not shown fastest (undecided)" in res["reason"]
    assert "indistinguishable from it at this replicate count" in res["reason"]
    assert "(2, 1) 1.11 [1.00, 1.25]" in res["reason"]  # the CI reaches 1: not slower


def test_duo_fastest_with_separated_cis_ranks(tmp_path, duo8):
    # The thesis' pair (1, 1) made ~10× faster: every other pair's ratio CI lies above 1. The gains are
    # surely off the thesis' (flags false), so the claim is partly, decided.
    res = report.RULES["duo"]([_duo(tmp_path, duo8, (1.0, 1.0), 0.1)], rule_of("duo_result"))
    assert "(1, 1) is fastest" in res["reason"] and "slower than it" in res["reason"], res["reason"]
    assert res["verdict"] == PARTLY
    # ... and made ~10× slower: the others are faster, the flag is false and the claim not reproduced.
    res = report.RULES["duo"]([_duo(tmp_path, duo8, (1.0, 1.0), 10.0)], rule_of("duo_result"))
    assert "(1, 1) is not fastest" in res["reason"] and "faster than it" in res["reason"]
    assert res["verdict"] == NOT


@pytest.fixture(scope="module")
def sweep10(tmp_path_factory):
    """studies/sweeps/twist_sweep.toml in its thesis slice (random start, screen 70, LM) at β = 10° and
    150°, 10 replicates: every run reaches β (mod 360°)."""
    if not EXE:
        pytest.skip("HMCO_EXE not set")
    import subprocess

    out = tmp_path_factory.mktemp("sweep") / "sweep.h5"
    subprocess.run([EXE, "run", os.path.join(REPO, "studies", "sweeps", "twist_sweep.toml"), "-o", str(out),
                    "--overwrite", "--threads", "1", "-q", "--set", "study.replicates=10",
                    "--set", 'sweep."scenario.twist_deg"=[10, 150]', "--set", 'sweep."scenario.start"=["random"]',
                    "--set", 'sweep."scenario.screen"=[70]', "--set", 'sweep."learning.update"=["lm"]'], check=True)
    return str(out)


def _stuck_at_large_beta(tmp_path, source):
    """The sweep with every β = 150° run ending at θ = 0° (150° from β: a local minimum)."""
    def mutate(f):
        beta = dict(zip(range(2), [10.0, 150.0]))
        cells = f["_nc4_non_coord_cell"][()]
        for run in range(len(cells)):
            if beta[int(cells[run])] == 150.0:
                hmco_testfiles.set_final(f, run, [0.0])
    return hmco.load(hmco_testfiles.variant(source, tmp_path / "stuck.h5", mutate))


def test_twist_sweep_drop_by_its_ci(tmp_path, sweep10):
    rule = rule_of("twist_sweep_local_minima")
    ds = hmco.load(sweep10)
    assert list(hmco.io.per_cell(ds, "scenario.twist_deg").astype(float)) == [10.0, 150.0]
    # No drop: 10 of 10 at both β; the drop's CI [−28, 28] points straddles the partly threshold.
    res = report.RULES["twist_sweep"]([ds], rule)
    assert res["verdict"] == UNDECIDED and "drop 0 points [-28, 28]" in res["reason"], res["reason"]
    # Every large-β run stuck: the drop's CI [61, 100] lies above 40 points, but the small-β share's
    # CI [72, 100] straddles 90% — reproduced or partly.
    stuck = _stuck_at_large_beta(tmp_path, sweep10)
    res = report.RULES["twist_sweep"]([stuck], rule)
    v = res["verdict"]
    assert v == UNDECIDED and (v.weakest, v.strongest) == (PARTLY, REPRODUCED), res["reason"]
    assert "100% [72, 100] of runs reach β" in res["reason"] and "the CI straddles 90%" in res["reason"]
    assert "drop 100 points [61, 100] (95% CIs), ≥ 40" in res["reason"]
    # ... decided once the small-β threshold is one its CI clears.
    res = report.RULES["twist_sweep"]([stuck], dict(rule, small_share_min=0.7))
    assert res["verdict"] == REPRODUCED, res["reason"]


def test_precision_study_cells_are_judged_on_their_own_run_counts(tmp_path):
    # tests/reliability/data/precision_study.toml stops its cells at 60, 50 and 50 runs: each cell's
    # Wilson CI (and so its verdict) is the one hmco.summary gives from that cell's own runs.
    if not EXE:
        pytest.skip("HMCO_EXE not set")
    import subprocess

    out = tmp_path / "precision.h5"
    subprocess.run([EXE, "run", os.path.join(REPO, "tests", "reliability", "data", "precision_study.toml"), "-o",
                    str(out), "-q", "--threads", "1"], check=True)
    ds = hmco.load(str(out))
    s = hmco.summary(ds)
    res = report.RULES["joystick_reach"]([ds], rule_of("joystick_beta10_converges"))
    rows = res["table"][1:]
    assert [r[1] for r in rows] == s["within_n"].values.tolist() and len(set(r[1] for r in rows)) > 1
    for c, row in enumerate(rows):
        lo, hi = float(s["within_low"][c]), float(s["within_high"][c])
        assert row[3] == base.ci_pct(lo, hi)
        assert row[-1] == base.by_threshold_ci(lo, hi, 0.9, 0.5)


# --- the interval helpers the twist-sweep rule adds (hmco.intervals) -------------------------------

def test_mean_share_of_equal_cells_is_the_pooled_wilson():
    assert stats.wilson_mean_share([3, 5, 8], [8, 8, 8]) == pytest.approx(stats.wilson(16, 24))
    # ragged: the mean of the shares (not the pooled 13/21) at n_eff = 9 / (1/8 + 1/5 + 1/8) = 20
    p, lo, hi = stats.wilson_mean_share([3, 5, 0], [8, 5, 8])
    assert p == pytest.approx((3 / 8 + 1 + 0) / 3)
    assert (lo, hi) == pytest.approx(stats.wilson(p * 20, 20)[1:])
    assert all(math.isnan(x) for x in stats.wilson_mean_share([0], [0]))


def test_newcombe_difference_of_shares():
    # Newcombe (Stat Med 1998) Table II, example (a): 56/70 − 48/80 = 0.2, method 10: [0.0524, 0.3339].
    d, lo, hi = stats.newcombe_diff(stats.wilson(56, 70), stats.wilson(48, 80))
    assert d == pytest.approx(0.2) and lo == pytest.approx(0.0524, abs=1e-4) and hi == pytest.approx(0.3339, abs=1e-4)
    d, lo, hi = stats.newcombe_diff(stats.wilson(8, 8), stats.wilson(0, 8))  # 100% vs 0%: not [1, 1]
    assert d == 1.0 and 0.5 < lo < 1.0 and hi == 1.0
