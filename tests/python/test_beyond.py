"""Beyond the thesis (engine/MODEL.md §6.4–§6.5): the fixed human ("none", the default) leaves today's results
bit-identical to the golden files; the adapting seesaw human's variables in the file, in hmco.load
(older files read as NaN), in its rule and its figure; the LM-λ rule on a small grid.

Input: HMCO_EXE (set by ctest); the tests that run hmco skip without it."""
import os
import subprocess

import numpy as np
import pytest

import hmco
import hmco.scenarios.joystick
from hmco import figures, report
from hmco.rules import PENDING, RULES, VERDICTS

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
GOLDEN = os.path.join(REPO, "data", "golden")
EXE = os.environ.get("HMCO_EXE")
needs_exe = pytest.mark.skipif(not EXE, reason="HMCO_EXE not set")
JUDGED = set(VERDICTS) - {PENDING}  # a rule that ran: decided, or undecided by its CIs
VALUES = ("status", "n_updates", "n_episodes", "n_steps", "n_skipped_loops", "theta_final", "theta", "grad",
          "return_mean", "n_loop_episodes", "sigma")


def _run(study, out, *sets):
    cmd = [EXE, "run", study, "-o", str(out), "--overwrite", "--threads", "1", "-q"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return out


@needs_exe
@pytest.mark.parametrize("name", ["seesaw_tiny", "seesaw_duo_tiny", "joystick_tiny", "joystick_fail"])
def test_default_human_is_bit_identical_to_the_golden_files(tmp_path, name):
    import h5py

    new = _run(os.path.join(GOLDEN, name + ".toml"), tmp_path / "new.h5")
    with h5py.File(os.path.join(GOLDEN, name + ".h5"), "r") as a, h5py.File(new, "r") as b:
        for v in VALUES:
            x, y = a[v][()], b[v][()]
            assert x.dtype == y.dtype and x.shape == y.shape, v
            assert x.tobytes() == y.tobytes(), f"{name}: {v} differs from the golden file"
        # The scenario's declared outputs (schema 3) hold what the golden files (schema 2) held under
        # their fixed names; a fixed variable the scenario does not declare (a joystick's zeta) was NaN.
        kind = name.split("_")[0]
        outputs = b.attrs["scenario_outputs"].split()
        for out, old, *_ in hmco.io.SCHEMA2_OUTPUTS[kind]:
            if out in outputs:
                assert a[old][()].tobytes() == b[out][()].tobytes(), f"{name}: {out} differs from the golden {old}"
        for old in ("zeta",):
            if old not in [o for _, o, *_ in hmco.io.SCHEMA2_OUTPUTS[kind]]:
                assert np.isnan(a[old][()]).all() and old not in b
        assert outputs == (["zeta"] if kind == "seesaw" else []), outputs
        # a study without an adapting human has no human variables (as the golden files, which predate them)
        assert "human_kp" not in a and "human_kp" not in b and "human_kp_final" not in b


def test_older_files_read_the_human_as_nan():
    ds = hmco.load(os.path.join(GOLDEN, "seesaw_tiny.h5"))
    assert ds["human_kp"].dims == ("run", "update") and np.isnan(ds["human_kp"].values).all()
    assert ds["human_kp_final"].dims == ("run",) and np.isnan(ds["human_kp_final"].values).all()


@needs_exe
def test_slacking_preset_records_the_adapting_human_and_its_rule_and_figure(tmp_path):
    out = _run(os.path.join(REPO, "studies", "beyond", "seesaw_slacking.toml"), tmp_path / "s.h5",
               "study.replicates=4", "learning.max_updates=6", "learning.n_max=20")
    ds = hmco.load(out)
    adapt = hmco.io.per_cell(ds, "human.adapt").astype(str)
    cells = ds["cell"].values.astype(int)
    n = ds["n_updates"].values
    for r in range(ds.sizes["run"]):
        h = ds["human_kp"].values[r]
        if adapt[cells[r]] == "none":
            assert np.isnan(h).all() and np.isnan(ds["human_kp_final"].values[r])
        else:
            assert h[0] == 10.0  # row 0: scenario.human_kp
            assert np.isfinite(h[: n[r] + 1]).all() and np.isnan(h[n[r] + 1:]).all()
            assert np.isfinite(ds["human_kp_final"].values[r])
    claim = {c["id"]: c for c in report.load_reference(report.DEFAULT_BEYOND)}["seesaw_slacking"]
    res = RULES[claim["rule"]["kind"]]([ds], dict(claim["rule"], B=200))
    assert res["verdict"] in JUDGED
    assert len(res["table"]) == 5  # header + 2 human models × 2 exploration modes
    names = [f["name"] for f in figures.figures_for(ds, str(tmp_path / "fig"))]
    assert "human_gains" in names


@needs_exe
def test_lm_lambda_rule_names_the_lambda_range(tmp_path):
    out = _run(os.path.join(REPO, "studies", "beyond", "lm_lambda.toml"), tmp_path / "l.h5",
               "study.replicates=3", "learning.max_updates=10", 'sweep."learning.lm_lambda0"=[0.1, 1.0]',
               'sweep."learning.lm_lambda_decay"=[0.9]', 'sweep."scenario.twist_deg"=[10]')
    ds = hmco.load(out)
    claim = {c["id"]: c for c in report.load_reference(report.DEFAULT_BEYOND)}["lm_lambda"]
    res = RULES["lm_lambda"]([ds], dict(claim["rule"], B=100))
    assert res["verdict"] in JUDGED
    assert len(res["table"]) == 1 + 2  # header + 2 λ0 × 1 decay × 1 β
    assert "λ0 0.1" in res["reason"] and "λ0 1" in res["reason"]


@needs_exe
def test_twist_change_preset_and_its_rule(tmp_path):
    # The preset on a small grid: harmonic vs constant, a change after update 5 or 25 of 30.
    out = _run(os.path.join(REPO, "studies", "beyond", "twist_change.toml"), tmp_path / "t.h5",
               "study.replicates=4", "learning.max_updates=30", 'sweep."learning.alpha0"=[0.9]',
               'sweep."learning.alpha_schedule"=["harmonic", "constant"]', 'sweep."scenario.twist_change_update"=[5, 25]',
               'sweep."scenario.twist_change_deg"=[90.0]', 'sweep."scenario.twist_change_span"=[1]')
    ds = hmco.load(str(out))
    assert (ds["n_updates"].values == 30).all()  # patience > max_updates: every run is judged at the end
    np.testing.assert_array_equal(hmco.scenarios.joystick.joystick_beta_deg(ds), 100.0)
    trace = hmco.scenarios.joystick.joystick_beta_trace_deg(ds, 0, 31)
    u = int(ds["twist_change_update_run"].values[0])
    assert (trace[:u] == 10.0).all() and (trace[u:] == 100.0).all()
    claim = {c["id"]: c for c in report.load_reference(report.DEFAULT_BEYOND)}["twist_change"]
    res = RULES["twist_change"]([ds], claim["rule"])
    assert res["verdict"] in JUDGED
    assert len(res["table"]) == 1 + 4 and "after update 25" in res["reason"]
    # the harmonic cells' remaining step budget α0·(H_30 − H_u), exact from fractions
    from fractions import Fraction
    from hmco.rules.base import g
    from hmco.rules.twist_change import harmonic_budget
    for u in (5, 25):
        exact = 0.9 * float(sum(Fraction(1, t) for t in range(u + 1, 31)))
        assert abs(harmonic_budget(0.9, u, 30) - exact) < 1e-12
        assert f"{g(exact)} (α0 = 0.9, u = {u}, T = 30)" in res["reason"]
    for row in res["table"][1:]:
        assert row[-1] in ("tracks", "fails", "undecided")
    figs = {f["name"] for f in figures.figures_for(ds, str(tmp_path / "figs"))}
    assert set(claim["figures"]) <= figs and "tracking" in figs


def test_older_joystick_files_read_the_human_x_as_nan():
    ds = hmco.load(os.path.join(GOLDEN, "joystick_tiny.h5"))
    assert ds["human_x"].dims == ("run", "update") and np.isnan(ds["human_x"].values).all()
    assert ds["human_x_final"].dims == ("run",) and np.isnan(ds["human_x_final"].values).all()
    assert ds["human_x"].attrs["units"] == "rad"


@needs_exe
def test_joystick_adapting_human_preset_and_its_rule(tmp_path):
    # The preset on a small grid: the fixed vs the two-state human, a learning vs a frozen machine.
    out = _run(os.path.join(REPO, "studies", "beyond", "joystick_adapting_human.toml"), tmp_path / "j.h5",
               "study.replicates=6", "learning.max_updates=12", 'sweep."learning.alpha0"=[0.9]',
               'sweep."human.rate_slow"=[0.02]')
    ds = hmco.load(str(out))
    adapt = hmco.io.per_cell(ds, "human.adapt").astype(str)
    cells = ds["cell"].values.astype(int)
    assert (ds["n_updates"].values == 12).all()  # patience > max_updates
    for r in range(ds.sizes["run"]):
        x = ds["human_x"].values[r]
        if adapt[cells[r]] == "none":
            assert np.isnan(x).all() and np.isnan(ds["human_x_final"].values[r])
        else:
            assert x[0] == 0.0 and np.isfinite(x[:13]).all()  # row 0: human.x0_deg
            assert ds["human_x_final"].values[r] == x[12]
            assert 0.0 < x[1] < np.radians(40.0)  # the human learns towards β from the first update
    claim = {c["id"]: c for c in report.load_reference(report.DEFAULT_BEYOND)}["joystick_adapting_human"]
    res = RULES["adapting_human"]([ds], claim["rule"])
    assert res["verdict"] in JUDGED
    assert len(res["table"]) == 1 + 4  # header + adapt × bounds
    assert "than the machine alone" in res["reason"] and "than the human alone" in res["reason"]
    frozen_human = [row for row in res["table"][1:] if "[0.0, 0.0]" in row[0] and "two_state" in row[0]]
    assert frozen_human and frozen_human[0][2].startswith("0%")  # the human alone does not reach β in 12 updates

    figs = {f["name"]: f for f in figures.figures_for(ds, str(tmp_path / "figs"))}
    assert set(claim["figures"]) <= set(figs) and os.path.getsize(figs["human_compensation"]["png"]) > 0


@needs_exe
def test_hyperparameters_presets_and_their_rule_and_figure(tmp_path):
    # Both Saltelli presets on a small design: 4 base rows, 2 replicates, 10 updates.
    claim = {c["id"]: c for c in report.load_reference(report.DEFAULT_BEYOND)}["hyperparameters"]
    files = []
    for name in claim["studies"]:
        out = _run(os.path.join(REPO, "studies", "beyond", f"{name}.toml"), tmp_path / f"{name}.h5",
                   "study.replicates=2", "learning.max_updates=10", "design.samples=4")
        ds = hmco.load(str(out))
        d = len(ds.attrs["design_factors"].split())
        assert ds.attrs["design_method"] == "saltelli" and ds.sizes["cell"] == 4 * (d + 2)
        files.append(ds)
    res = RULES["hyperparameters"](files, claim["rule"])
    assert res["verdict"] in JUDGED
    factors = sum(len(ds.attrs["design_factors"].split()) for ds in files)
    assert len(res["table"]) == 1 + factors
    assert {row[1] for row in res["table"][1:]} == set(claim["rule"]["metric"].values())
    for row in res["table"][1:]:
        assert row[-1] in ("matters", "inert", "undecided")
    assert all(name in res["reason"] for name in claim["studies"])
    for ds in files:
        figs = {f["name"] for f in figures.figures_for(ds, str(tmp_path / "figs"))}
        assert set(claim["figures"]) <= figs


def test_hyperparameters_verdict_follows_the_named_factors(monkeypatch):
    # The verdict from the thesis-named factors (α0, γ, init.*) only: every one matters → reproduced,
    # every one inert → not reproduced, a mix → partly; other factors do not count. A factor whose ST CI
    # straddles min_st makes the verdict undecided only where its side would change it.
    import sys

    import xarray as xr
    import hmco.rules.hyperparameters as rule

    keys = ["learning.alpha0", "learning.gamma", "agents.machine.init.theta_deg", "learning.lm_lambda0"]

    def fake_file(st_low, st_high):
        ds = xr.Dataset({f"f{i}": ("cell", np.zeros(1), {"config_key": k}) for i, k in enumerate(keys)},
                        attrs={"study_name": "s"})
        s = xr.Dataset({n: ("factor", v) for n, v in {
            "S1": np.zeros(4), "S1_low": np.zeros(4), "S1_high": np.zeros(4),
            "ST": (np.asarray(st_low) + np.asarray(st_high)) / 2,
            "ST_low": np.asarray(st_low, float), "ST_high": np.asarray(st_high, float)}.items()},
            coords={"factor": [f"f{i}" for i in range(4)]}, attrs={"metric": "m", "samples": 8})
        return ds, s

    matters, inert, open_ = (0.5, 0.9), (0.0, 0.01), (0.0, 0.9)  # ST CIs against min_st = 0.05
    for cis, want in (((matters, matters, matters, inert), "reproduced"),
                      ((inert, inert, inert, matters), "not reproduced"),
                      ((matters, inert, matters, matters), "partly"),
                      ((matters, open_, matters, inert), "undecided"),  # reproduced or partly
                      ((inert, open_, matters, inert), "partly"),  # partly either way
                      ((matters, matters, matters, open_), "reproduced")):  # not a named factor
        ds, s = fake_file([c[0] for c in cis], [c[1] for c in cis])
        monkeypatch.setattr(sys.modules["hmco.sensitivity"], "sensitivity", lambda *_a, _s=s, **_k: _s)
        assert rule.rule_hyperparameters([ds], {"min_st": 0.05})["verdict"] == want, cis
