"""Figures render without warnings; the report's verdicts follow the data (golden files of data/golden)."""
import json
import os
import shutil
import sys
import warnings

import numpy as np
import pytest

pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")
pytest.importorskip("matplotlib")

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "analysis", "python"))
import hmco  # noqa: E402
from hmco import figures, report  # noqa: E402

GOLDEN = os.path.join(REPO, "data", "golden")
REFERENCE = os.path.join(REPO, "data", "thesis_reference.toml")


def _golden(name):
    return os.path.join(GOLDEN, name + ".h5")


@pytest.mark.parametrize("name, expected", [
    ("joystick_tiny", {"theta_traces", "theta_box_wrapped", "theta_box_raw", "reward", "gradient"}),
    ("seesaw_tiny", {"reward", "zeta", "gains", "gradient", "response"}),
    ("seesaw_duo_tiny", {"reward", "zeta", "gains", "gradient", "response"}),
])
def test_figures_render_without_warnings(tmp_path, name, expected):
    ds = hmco.load(_golden(name))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        figs = figures.figures_for(ds, str(tmp_path))
    assert {f["name"] for f in figs} == expected
    for f in figs:
        assert os.path.getsize(f["png"]) > 10_000, f["png"]
        assert os.path.getsize(f["svg"]) > 10_000, f["svg"]
        assert f"{ds.sizes['run']} runs" in f["title"]


def test_sweep_figures_render_without_warnings(tmp_path):
    ds = hmco.load(_golden("seesaw_duo_tiny"))  # 4 cells: force the sweep layout
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        figs = figures.figures_for(ds, str(tmp_path), max_cells=2)
    assert {f["name"] for f in figs} >= {"sweep_zeta_final", "sweep_final_machine2.kd"}
    for f in figs:
        assert os.path.getsize(f["png"]) > 10_000


def test_figures_cli(tmp_path):
    assert figures.main([_golden("joystick_fail"), "-o", str(tmp_path)]) == 0
    assert os.path.exists(tmp_path / "joystick_fail_theta_traces.png")
    bad = tmp_path / "bad.h5"
    bad.write_text("not hdf5")
    assert figures.main([str(bad), "-o", str(tmp_path)]) == 2


def _results(tmp_path, mapping):
    d = tmp_path / "results"
    d.mkdir(parents=True)
    for study, golden in mapping.items():
        shutil.copy(_golden(golden), d / f"{study}.h5")
    return d


def _verdicts(results):
    return {c["id"]: r for c, r in results}


def test_reference_lists_every_spec_claim():
    claims = report.load_reference(REFERENCE)
    ids = [c["id"] for c in claims]
    assert len(ids) == len(set(ids))
    for c in claims:
        for key in ("id", "title", "statement", "thesis_value", "source", "studies", "figures", "rule"):
            assert key in c, (c.get("id"), key)
        assert c["rule"]["kind"] in report.RULES or c["rule"]["kind"] == "complexity"
    for needed in ("joystick_beta10_converges", "joystick_beta50_converges", "joystick_beta120_stuck",
                   "seesaw_kd", "duo_result", "lm_vs_sga", "complexity"):
        assert needed in ids


def _reference_with(tmp_path, claim_id, **rule):
    """The thesis' claims file with `rule` keys of one claim changed, written to tmp_path."""
    import tomllib

    from hmco import toml_write

    with open(REFERENCE, "rb") as f:
        ref = tomllib.load(f)
    for c in ref["claim"]:
        if c["id"] == claim_id:
            c["rule"].update(rule)
    path = tmp_path / "reference.toml"
    path.write_text(toml_write.dumps(ref))
    return str(path)


def test_verdict_follows_the_data(tmp_path):
    # The same claim (β = 50° converges) on a good file and on the failing golden (α0 = 1e-4). The good
    # golden's 8 of 8 runs per cell (Wilson CI [68%, 100%]) cannot decide the thesis' 90% — at that
    # threshold the claim is undecided — so the good file is judged at 65%.
    assert _verdicts(report.evaluate(_results(tmp_path / "t", {"joystick_beta50": "joystick_tiny"}), REFERENCE,
                                     bench_dir=None)[0])["joystick_beta50_converges"]["verdict"] == "undecided"
    ref = _reference_with(tmp_path, "joystick_beta50_converges", share_reproduced=0.65)
    good = _verdicts(report.evaluate(_results(tmp_path / "a", {"joystick_beta50": "joystick_tiny"}),
                                     ref, bench_dir=None)[0])
    bad = _verdicts(report.evaluate(_results(tmp_path / "b", {"joystick_beta50": "joystick_fail"}),
                                    REFERENCE, bench_dir=None)[0])
    assert good["joystick_beta50_converges"]["verdict"] == "reproduced"
    assert "share 100% [68, 100] ≥ 65%" in good["joystick_beta50_converges"]["reason"]
    assert bad["joystick_beta50_converges"]["verdict"] == "not reproduced"
    reason = bad["joystick_beta50_converges"]["reason"]
    assert "β = 50°: 0% of 8 runs end within 2°" in reason and "share 0% [0, 32] < 50%" in reason


def test_missing_studies_are_pending(tmp_path):
    res = _verdicts(report.evaluate(_results(tmp_path, {}), REFERENCE, bench_dir=str(tmp_path))[0])
    for cid, r in res.items():
        assert r["verdict"] == "pending", cid
    assert res["lm_vs_sga"]["reason"] == "study update_rules not run."
    assert "benchmark results not found" in res["complexity"]["reason"]


def test_complexity_from_benchmark_json(tmp_path):
    rows = []
    for K in (10, 50, 200):
        for H in (1, 4, 8):
            for exponent_h in (0,):
                rows.append({"name": f"policy_update/K:{K}/H:{H}", "run_type": "iteration",
                             "real_time": 3.0 * K ** 1.0 * H ** exponent_h, "time_unit": "us"})
    (tmp_path / "b.json").write_text(json.dumps({"benchmarks": rows}))
    pts = report.read_policy_update_benchmarks(str(tmp_path))
    a, b, c = report.fit_complexity(pts)
    assert abs(b - 1) < 1e-9 and abs(c) < 1e-9
    rule = {r["id"]: r for r in report.load_reference(REFERENCE)}["complexity"]["rule"]
    assert report.rule_complexity(str(tmp_path), rule)["verdict"] == "reproduced"
    rows = [dict(r, real_time=r["real_time"] * float(r["name"].split("H:")[1])) for r in rows]  # T ∝ K·H
    (tmp_path / "b.json").write_text(json.dumps({"benchmarks": rows}))
    assert report.rule_complexity(str(tmp_path), rule)["verdict"] == "not reproduced"
    # benches/run_all's summary format: Google Benchmark entries under "raw", median aggregates win.
    raw = {r["name"]: dict(r, run_name=r["name"], run_type="aggregate", aggregate_name=agg,
                           seconds_per_update=(1e-6 * r["real_time"] if agg == "median" else 1.0))
           for r in rows for agg in ("median",)}
    raw["policy_update/K:10/H:1 stddev"] = dict(rows[0], run_name=rows[0]["name"], run_type="aggregate",
                                                 aggregate_name="stddev", seconds_per_update=99.0)
    (tmp_path / "b.json").write_text(json.dumps({"raw": raw, "policy_update": {}}))
    pts = report.read_policy_update_benchmarks(str(tmp_path))
    assert len(pts) == 9 and all(t < 1 for _, _, t in pts)
    assert report.rule_complexity(str(tmp_path), rule)["verdict"] == "not reproduced"


def test_complexity_is_judged_per_feature_family(tmp_path):
    # Dense features T ∝ K·H, compact features T ∝ K (support:3 entries): not reproduced for dense,
    # reproduced for compact, partly overall, and the reason names both.
    rows = []
    for K in (100, 500, 2000):
        for H in (64, 256, 1024):
            for support, t in ((0, 3.0 * K * H), (3, 3.0 * K)):
                rows.append({"name": f"policy_update/K:{K}/H:{H}/support:{support}", "run_type": "iteration",
                             "real_time": t, "time_unit": "us"})
    (tmp_path / "b.json").write_text(json.dumps({"benchmarks": rows}))
    assert len(report.read_policy_update_benchmarks(str(tmp_path), support=3)) == 9
    rule = {r["id"]: r for r in report.load_reference(REFERENCE)}["complexity"]["rule"]
    res = report.rule_complexity(str(tmp_path), rule)
    assert res["verdict"] == "partly"
    assert "dense (O(K·H) predicted)" in res["reason"] and "→ not reproduced" in res["reason"]
    assert "compact (rbf_support = 3, H ≥ 64) (O(K + H) predicted)" in res["reason"] and "→ reproduced" in res["reason"]
    assert {row[0] for row in res["table"][1:]} == {"dense", "compact (rbf_support = 3, H ≥ 64)"}


def test_seesaw_rules_run_on_goldens(tmp_path):
    res = _verdicts(report.evaluate(_results(tmp_path, {"seesaw_human": "seesaw_tiny", "seesaw_duo": "seesaw_duo_tiny"}),
                                    REFERENCE, bench_dir=None)[0])
    # The tiny seesaw learns k_d ≈ 1.2 in 40 updates, far from the thesis' 16 and 3.8.
    assert res["seesaw_kd"]["verdict"] in ("not reproduced", "partly")
    assert "vs thesis 16" in res["seesaw_kd"]["reason"]
    assert res["seesaw_hyperparameters"]["verdict"] == "partly"  # 6 runs per cell, not 100
    assert res["duo_hyperparameters"]["verdict"] == "partly"  # pairs present (+ (2, 2)), 4 runs per cell
    # Its gains are surely off the thesis' (every CI outside ± 25%), but with 4 runs per pair no ratio
    # of median settle episodes excludes 1: "fastest" is undecided, and with it the claim — not
    # reproduced or partly, as the ranking would fall (decided rankings: tests/python/test_report_cis.py).
    duo = res["duo_result"]["verdict"]
    assert duo == "undecided" and (duo.weakest, duo.strongest) == ("not reproduced", "partly")
    assert "indistinguishable from it at this replicate count" in res["duo_result"]["reason"]


def test_report_files(tmp_path):
    results = _results(tmp_path, {"joystick_beta10": "joystick_tiny", "joystick_beta50": "joystick_fail"})
    out = tmp_path / "report"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rc = report.main([str(results), "-o", str(out), "--bench-dir", str(tmp_path)])
    assert rc == 0
    html = (out / "index.html").read_text()
    md = (out / "report.md").read_text()
    assert "joystick_beta10_converges" in html and "reproduced" in html and "not reproduced" in html
    assert "pending" in html and "study seesaw_human not run" in html
    for src in [s.split("'")[0] for s in html.split("src='")[1:]]:
        assert not os.path.isabs(src) and (out / src).exists(), src
    assert "figures/joystick_tiny_theta_box_wrapped.png" in md
    assert "**Verdict: not reproduced.**" in md
