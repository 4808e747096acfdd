"""The report's verdict rules (hmco.rules) judge the kept runs of a cell — finished, not diverged —
exactly the runs `hmco summarize` and hmco.summary compute over; checked on golden files
changed to hold diverged and pending runs in places that would move the verdict if they counted."""
import json
import math
import os
import sys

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
from hmco.rules import reach  # noqa: E402
from hmco.rules.base import kept_cells  # noqa: E402

REFERENCE = os.path.join(REPO, "data", "thesis_reference.toml")
DIVERGED = 3


def rule_of(claim_id):
    return {c["id"]: c for c in report.load_reference(REFERENCE)}[claim_id]["rule"]



def joystick_variant(tmp_path):
    """joystick_tiny (β = 10°, cells fixed/random start, 8 runs each, all near β) with cell 0's runs
    0, 1 diverged 90° away from β and cell 1's run 8 diverged on the alias β + 360°, run 9 pending."""
    def mutate(f):
        for run, deg in ((0, 100.0), (1, -80.0), (8, 370.0)):
            hmco_testfiles.set_final(f, run, [math.radians(deg)])
            f["status"][run] = DIVERGED
        hmco_testfiles.make_pending(f, 9)
    return hmco.load(hmco_testfiles.variant(hmco_testfiles.golden("joystick_tiny"), tmp_path / "joy.h5", mutate))


def test_reach_counts_only_kept_runs(tmp_path):
    ds = joystick_variant(tmp_path)
    # 6 of 6 kept runs (Wilson CI [61%, 100%]) decide only a threshold below 61%: at the thesis' 90% the
    # cells are undecided, so the thresholds here are 60% / 30%. Counted, the two runs 90° off would
    # make cell 0 6 of 8 (CI [41%, 93%], straddling 60%: undecided).
    rule = dict(rule_of("joystick_beta10_converges"), share_reproduced=0.6, share_partly=0.3)
    res = report.RULES["joystick_reach"]([ds], rule)
    assert res["verdict"] == "reproduced", res["reason"]
    rows = {r[0]: r for r in res["table"][1:]}
    assert [rows[lab][1] for lab in rows] == [6, 6]  # kept runs per cell
    assert all(r[4] == 0 and r[5] == 0 for r in rows.values())  # no alias, nothing elsewhere
    assert "100% of 6 runs end within 2°" in res["reason"]


def test_reach_shares_equal_the_summary(tmp_path):
    ds = joystick_variant(tmp_path)
    s = hmco.summary(ds)
    within, alias = reach.cell_shares(ds, stats.ANGLE_TOL_DEG)
    for c, m in kept_cells(ds):
        r = reach.reach_numbers(ds, m, stats.ANGLE_TOL_DEG, True)
        assert (r["within"], r["n"]) == (s["within_hits"][c], s["within_n"][c])
        assert within[c] == s["within_share"][c]
        assert r["k0"] == s["winding_0"][c] and alias[c] == 0.0


def test_stuck_rule_ignores_diverged_runs(tmp_path):
    ds = joystick_variant(tmp_path)
    # 0 of 6 kept runs stuck (Wilson CI [0%, 39%]) lies below 50%, not below the thesis' 10%: the
    # thresholds here are 50% (partly) and 50% (alias). Counted, cell 0's two diverged runs 90° off
    # would be stuck in 2 of 8 (CI [7%, 59%], straddling 50%: undecided).
    rule = dict(rule_of("joystick_beta120_stuck"), stuck_partly=0.5, alias_partly=0.5)
    res = report.RULES["joystick_stuck"]([ds], rule)
    assert res["verdict"] == "not reproduced", res["reason"]  # no kept run is stuck or on an alias
    assert [r[1] for r in res["table"][1:]] == [6, 6] and "0% of 6 runs" in res["reason"]


def test_cell_without_kept_runs_has_no_share(tmp_path):
    def mutate(f):
        for run in range(8, 16):
            f["status"][run] = DIVERGED
    ds = hmco.load(hmco_testfiles.variant(hmco_testfiles.golden("joystick_tiny"), tmp_path / "div.h5", mutate))
    within, _ = reach.cell_shares(ds, 2.0)
    assert within[0] == 1.0 and math.isnan(within[1])
    res = report.RULES["joystick_reach"]([ds], rule_of("joystick_beta10_converges"))
    assert res["verdict"] == "not reproduced" and "n/a of 0 runs" in res["reason"]


def test_reward_compare_uses_kept_runs(tmp_path):
    ds = joystick_variant(tmp_path)
    res = report.RULES["joystick_reward_compare"]([ds], rule_of("joystick_beta10_fixed_faster"))
    runs = {r[0]: r[1] for r in res["table"][1:3]}
    assert runs == {"fixed": 6, "random": 6}
    assert res["table"][3][1] == 6  # pairs of replicates kept in both cells: 2..7


def test_seesaw_gain_values_drop_a_diverged_run(tmp_path):
    def mutate(f):  # seesaw_tiny: Σ = 1 in runs 0–5, Σ = 3 in runs 6–11; run 2's k_d runs away
        hmco_testfiles.set_final(f, 2, [1e5])
        f["status"][2] = DIVERGED
        for run in range(6, 12):
            f["status"][run] = DIVERGED
    ds = hmco.load(hmco_testfiles.variant(hmco_testfiles.golden("seesaw_tiny"), tmp_path / "see.h5", mutate))
    res = report.RULES["seesaw_gain_values"]([ds], rule_of("seesaw_kd"))
    by_sigma = {r[0]: r for r in res["table"][1:]}
    mean = float(hmco.summary(ds)["theta_final_mean"][0].sel(param=0))
    assert by_sigma["1"][1] == 5 and by_sigma["1"][2].startswith(f"{mean:.3g} ")
    assert by_sigma["3"][1] == 0 and "Σ = 3: none of its 6 runs kept" in res["reason"]
    assert res["verdict"] != "reproduced"  # Σ = 3 has nothing to judge


def test_duo_counts_kept_runs(tmp_path):
    def mutate(f):
        f["status"][5] = DIVERGED
    ds = hmco.load(hmco_testfiles.variant(hmco_testfiles.golden("seesaw_duo_tiny"), tmp_path / "duo.h5", mutate))
    res = report.RULES["duo"]([ds], rule_of("duo_result"))
    runs = [r[1] for r in res["table"][1:]]
    s = hmco.summary(ds)
    assert runs == sum(s[k] for k in stats.KEPT_LABELS).values.tolist()
    assert runs[1] == 3


def test_complexity_rule_fits_cpu_time(tmp_path):
    # Wall time ∝ K·H (a machine busy elsewhere), CPU time ∝ K: the rule judges the CPU time.
    entries = []
    for K in (10, 100, 1000):
        for H in (1, 2, 4):
            entries.append({"name": f"policy_update/K:{K}/H:{H}/real_time_median", "run_type": "aggregate",
                            "run_name": f"policy_update/K:{K}/H:{H}/real_time", "aggregate_name": "median",
                            "seconds_per_update": 1e-6 * K * H, "real_time": float(H), "cpu_time": 1.0,
                            "time_unit": "ms"})
    (tmp_path / "b.json").write_text(json.dumps({"benchmarks": entries}))
    pts = report.read_policy_update_benchmarks(str(tmp_path))
    assert [t for _, _, t in pts] == pytest.approx([1e-6 * K for K in (10, 100, 1000) for _ in range(3)])
    res = report.rule_complexity(str(tmp_path), rule_of("complexity"))
    assert res["verdict"] == "reproduced", res["reason"]
    assert "K^1.00" in res["reason"] and ("H^0.00" in res["reason"] or "H^-0.00" in res["reason"])
