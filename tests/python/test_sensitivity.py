"""hmco.sensitivity and `hmco sensitivity` (analysis/sensitivity/README.md).

* The NumPy copy of the estimators in hmco.sensitivity equals hmco._core.design_indices (the C++
  of analysis/sensitivity) on synthetic designs: Ishigami saltelli with two sweep groups, a
  missing value, a constant outcome, Morris trajectories.
* The file layer, on a result file made by `hmco run` (a [sweep] start × twist_deg) and given the
  design contract's root attributes and design_point with h5py (re-stamped, hmco_testfiles.variant):
  the command's CSV equals hmco.sensitivity of hmco.load of the file, the metric values equal
  `hmco summarize`'s columns, and a file without a design or with a design without A/B blocks is
  exit 2 (ValueError in Python) naming saltelli and morris.
* Through the engine (runs once the config loader knows [design]; skipped until then): an inert
  factor gets ST ≈ 0, a factor that alone sets the outcome S1 ≈ ST ≈ 1.
"""
import csv
import importlib
import math
import os
import subprocess

import numpy as np
import pytest

import hmco
import hmco_testfiles
from python_study_files import EXE, hmco_cli, needs_core, needs_exe

sens = importlib.import_module("hmco.sensitivity")


def _core():
    from hmco.study import _core as core
    return core()


def _ishigami_layout(N, seed, d=3):
    rng = np.random.default_rng(seed)
    A, B = rng.uniform(-math.pi, math.pi, (N, d)), rng.uniform(-math.pi, math.pi, (N, d))
    f = lambda x: np.sin(x[:, 0]) + 7 * np.sin(x[:, 1]) ** 2 + 0.1 * x[:, 2] ** 4 * np.sin(x[:, 0])
    blocks = [f(A), f(B)]
    for i in range(d):
        AB = A.copy()
        AB[:, i] = B[:, i]
        blocks.append(f(AB))
    return np.concatenate(blocks)


def _same(a, b, tol=1e-9):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape
    both_nan = np.isnan(a) & np.isnan(b)
    assert np.all(both_nan | np.isclose(a, b, rtol=tol, atol=tol)), (a, b)


def _check_equal(native, fallback):
    assert len(native) == len(fallback)
    for n, f in zip(native, fallback):
        for key in n:
            if isinstance(n[key], str):
                assert n[key] == f[key]
            else:
                _same(n[key], f[key])


@needs_core
def test_numpy_copy_equals_native_saltelli():
    y = _ishigami_layout(200, 1)
    y2 = _ishigami_layout(200, 2)
    y2[5] = np.nan                      # base row 5 of group 1 left out
    metric = np.concatenate([y, y2, np.full_like(y, 2.0)])   # group 2: V = 0
    P = len(y)
    args = (list(metric), "saltelli", ["x1", "x2", "x3"], 200, 0, [c % P for c in range(3 * P)], [], 300, 0.95, 7)
    native = _core().design_indices(*args)
    _check_equal(native, sens.design_indices(*args))
    assert native[1]["rows_dropped"] == 1 and "V = 0" in native[2]["note"]
    assert 0.2 < native[0]["S1"][0] < 0.45 and native[0]["ST_low"][1] < 0.4424 < native[0]["ST_high"][1] + 0.05


@needs_core
def test_numpy_copy_equals_native_morris():
    rng = np.random.default_rng(4)
    d, r, p = 3, 8, 4
    delta = p / (2 * (p - 1))
    values, y = [[] for _ in range(d)], []
    for _ in range(r):
        u = rng.integers(0, p, d) / (p - 1)
        pts = [u.copy()]
        for i in rng.permutation(d):
            u[i] += delta if u[i] + delta <= 1 + 1e-12 else -delta
            pts.append(u.copy())
        for q in pts:
            for i in range(d):
                values[i].append(10 + 5 * q[i])
            y.append(q[0] ** 2 + 3 * q[1] + 0 * q[2])
    args = (y, "morris", ["a", "b", "c"], r, p, list(range(len(y))), values, 100, 0.95, 1)
    native = _core().design_indices(*args)
    _check_equal(native, sens.design_indices(*args))
    assert native[0]["mu_star"][1] == pytest.approx(3) and native[0]["sigma"][1] == pytest.approx(0, abs=1e-12)
    assert native[0]["mu_star"][2] == 0


@needs_core
def test_bootstrap_defaults_and_rows_are_the_native_ones():
    assert sens.RESAMPLES == _core().sensitivity_default_resamples
    assert sens.SEED == _core().sensitivity_default_seed


@needs_core
def test_refusals_agree():
    for method in ("sobol", "lhs", "random", "grid"):
        args = ([1.0] * 8, method, ["a", "b"], 2, 0, list(range(8)), [], 100, 0.95, 1)
        for impl in (_core().design_indices, sens.design_indices):
            with pytest.raises(ValueError, match="saltelli.*morris"):
                impl(*args)
    with pytest.raises(ValueError):  # N < 2
        _core().design_indices([1.0] * 4, "saltelli", ["a", "b"], 1, 0, list(range(4)), [], 100, 0.95, 1)


# ---- the file layer ----

TWISTS = [10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65]  # P = 12 cells per sweep group
STUDY = {
    "study": {"name": "designfx", "replicates": 3, "seed": 3},
    "scenario": {"kind": "joystick", "twist_deg": 40.0},
    "learning": {"n_min": 5, "n_max": 15, "max_updates": 12},
    "sweep": {"scenario.start": ["fixed", "random"], "scenario.twist_deg": TWISTS},
}


_LOADER = {"knows_design": False}  # set by grid_file: does `hmco plan` accept a [design] table?


@pytest.fixture(scope="module")
def grid_file(tmp_path_factory):
    if not (EXE and os.access(EXE, os.X_OK)):
        pytest.skip("HMCO_EXE (the hmco program) is not set; ctest sets it")
    pytest.importorskip("h5py")
    d = tmp_path_factory.mktemp("sens")
    study = d / "designfx.toml"
    study.write_text(hmco.toml_write.dumps(STUDY))
    out = d / "grid.h5"
    done = hmco_cli("run", study, "-o", out, "-q")
    assert done.returncode == 0, done.stderr
    probe = d / "probe.toml"
    probe.write_text(hmco.toml_write.dumps(_design_study("sobol", 4)))
    _LOADER["knows_design"] = hmco_cli("plan", probe).returncode == 0
    return out


def _design_study(method, samples, levels=None):
    """STUDY with twist_deg as a [design] factor over the range of TWISTS instead of a sweep axis."""
    design = {"method": method, "samples": samples, "seed": 1,
              "ranges": {"scenario.twist_deg": {"low": float(TWISTS[0]), "high": float(TWISTS[-1])}}}
    if levels is not None:
        design["levels"] = levels
    return dict(STUDY, sweep={"scenario.start": STUDY["sweep"]["scenario.start"]}, design=design)


def _with_design(grid, dst, method, samples, factors="twist_deg", levels=None):
    """A file of `method` with factor twist_deg crossed with the sweep start: once [design] exists,
    `hmco run` of such a study; before, the grid file relabelled with the contract's attributes and
    design_point (twist_deg the factor: its 12 values, 12 = P, are as good as any design's points
    for the estimators; the Morris steps need only that consecutive values differ)."""
    if _LOADER["knows_design"]:
        study = os.path.join(os.path.dirname(dst), os.path.basename(dst) + ".toml")
        with open(study, "w") as f:
            f.write(hmco.toml_write.dumps(_design_study(method, samples, levels)))
        done = hmco_cli("run", study, "-o", dst, "-q", "--overwrite")
        assert done.returncode == 0, done.stderr
        return dst

    def mutate(f):
        P = len(TWISTS)
        f.attrs["design_method"] = method
        f.attrs["design_factors"] = factors
        f.attrs["design_samples"] = np.int64(samples)
        f.attrs["design_seed"] = np.uint64(1)
        f.attrs["design_scramble"] = np.int32(0)
        if levels is not None:
            f.attrs["design_levels"] = np.int32(levels)
        f.create_dataset("design_point", data=(np.arange(f["cell"].shape[0]) % P).astype(np.int32))
        f["design_point"].dims[0].attach_scale(f["cell"])
    return hmco_testfiles.variant(grid, dst, mutate)


def _read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _num(s):
    return math.nan if s in ("", "n/a", "nan") else float(s)


@needs_exe
@pytest.mark.parametrize("metric", [None, "within_share", "error_median", "settle_episodes_median",
                                    "machine.theta_mean", "var:n_steps"])
def test_command_equals_python_saltelli(grid_file, tmp_path, metric):
    f = _with_design(grid_file, tmp_path / "saltelli.h5", "saltelli", 4)   # d = 1: P = 3 N = 12
    out = tmp_path / "s.csv"
    done = hmco_cli("sensitivity", f, "--csv", out, "--resamples", 200, "--seed", 5,
                    *(("--metric", metric) if metric else ()))
    assert done.returncode == 0, done.stderr
    assert "S1" in done.stdout and "start = fixed" in done.stdout and "start = random" in done.stdout
    rows = _read_csv(out)
    assert [r["start"] for r in rows] == ["fixed", "random"] and all(r["factor"] == "twist_deg" for r in rows)
    ds = hmco.load(f)
    s = hmco.sensitivity(ds, metric=metric, resamples=200, seed=5)
    assert s.attrs["metric"] == (metric or "within_share")
    assert list(s["start"].values) == ["fixed", "random"]
    for g, r in enumerate(rows):
        for key in ("S1", "S1_low", "S1_high", "ST", "ST_low", "ST_high"):
            _same(_num(r[key]), float(s[key].values[g, 0]), 1e-12)
        _same(_num(r["V"]), float(s["V"].values[g]), 1e-12)
    if metric is None:  # the NumPy copy on the same file: the same numbers
        fallback = hmco.sensitivity(ds, resamples=200, seed=5, native=False)
        for key in ("S1", "S1_low", "S1_high", "ST", "ST_low", "ST_high"):
            _same(fallback[key].values, s[key].values, 1e-9)


@needs_exe
def test_metric_values_are_the_summary_columns(grid_file, tmp_path):
    f = _with_design(grid_file, tmp_path / "saltelli.h5", "saltelli", 4)
    out = tmp_path / "summary.csv"
    assert hmco_cli("summarize", f, "--csv", out).returncode == 0
    rows = _read_csv(out)
    ds = hmco.load(f)
    for name in ("within_share", "error_median", "error_mean", "settle_episodes_median", "machine.theta_mean"):
        _, values = sens.cell_metric(ds, name)
        _same([_num(r[name]) for r in rows], values, 1e-12)


@needs_exe
def test_command_equals_python_morris(grid_file, tmp_path):
    f = _with_design(grid_file, tmp_path / "morris.h5", "morris", 6, levels=4)   # d = 1: P = 2 N = 12
    out = tmp_path / "m.csv"
    done = hmco_cli("sensitivity", f, "--csv", out, "--metric", "machine.theta_mean")
    assert done.returncode == 0, done.stderr
    assert "mu*" in done.stdout
    rows = _read_csv(out)
    s = hmco.sensitivity(hmco.load(f), metric="machine.theta_mean")
    for g, r in enumerate(rows):
        for key in ("mu_star", "mu", "sigma"):
            _same(_num(r[key]), float(s[key].values[g, 0]), 1e-12)
    assert [int(r["effects"]) for r in rows] == [6, 6]


@needs_exe
def test_files_without_indices_are_refused(grid_file, tmp_path):
    done = hmco_cli("sensitivity", grid_file)
    assert done.returncode == 2 and "holds no design" in done.stderr, done.stderr
    with pytest.raises(ValueError, match="no design"):
        hmco.sensitivity(hmco.load(grid_file))
    for method in ("sobol", "lhs", "random"):
        f = _with_design(grid_file, tmp_path / f"{method}.h5", method, len(TWISTS))
        done = hmco_cli("sensitivity", f)
        assert done.returncode == 2 and '"saltelli"' in done.stderr and '"morris"' in done.stderr, done.stderr
        with pytest.raises(ValueError, match="saltelli"):
            hmco.sensitivity(hmco.load(f))
    bad = _with_design(grid_file, tmp_path / "badmetric.h5", "saltelli", 4)
    done = hmco_cli("sensitivity", bad, "--metric", "nonsense")
    assert done.returncode == 2 and "--metric nonsense" in done.stderr and "within_share" in done.stderr
    done = hmco_cli("sensitivity", bad, "--resamples", 5)
    assert done.returncode == 2 and "--resamples" in done.stderr
    existing = tmp_path / "existing.csv"
    existing.write_text("keep\n")
    done = hmco_cli("sensitivity", bad, "--csv", existing)
    assert done.returncode == 2 and existing.read_text() == "keep\n", done.stderr
    assert hmco_cli("sensitivity", bad, "--csv", existing, "--overwrite").returncode == 0
    assert existing.read_text().startswith("start,factor,S1,")


# ---- through the engine, once [design] exists (the designs branch) ----

E2E = {
    "study": {"name": "design_e2e", "replicates": 4, "seed": 1},
    "scenario": {"kind": "joystick", "twist_deg": 40.0},
    "learning": {"n_min": 5, "n_max": 15, "max_updates": 40},
    # learning.max_updates alone sets n_updates (no run of this study converges early: every run
    # of its grid twin ends at max_updates); twist_deg_end is read only by the linear_x and vortex
    # twist fields, so with the default uniform field it is inert.
    "design": {"method": "saltelli", "samples": 64, "seed": 1,
               "ranges": {"learning.max_updates": {"low": 10, "high": 60},
                          "scenario.twist_deg_end": {"low": 10.0, "high": 80.0}}},
}


@needs_exe
def test_engine_inert_and_sole_factor(tmp_path):
    study = tmp_path / "e2e.toml"
    study.write_text(hmco.toml_write.dumps(E2E))
    plan = hmco_cli("plan", study)
    if plan.returncode != 0 and "design" in plan.stderr:
        pytest.skip("the config loader does not know [design] yet (the designs branch): " + plan.stderr.strip()[:200])
    assert plan.returncode == 0, plan.stderr
    out = tmp_path / "e2e.h5"
    done = hmco_cli("run", study, "-o", out, "-q")
    assert done.returncode == 0, done.stderr
    s = hmco.sensitivity(hmco.load(out), metric="var:n_updates")
    factors = [str(f) for f in s["factor"].values]
    sole = [f for f in factors if "max_updates" in f][0]
    inert = [f for f in factors if "twist_deg_end" in f][0]
    st, s1 = s["ST"].sel(factor=inert), s["S1"].sel(factor=sole)
    assert abs(float(st)) < 0.02 and float(s["ST_high"].sel(factor=inert)) < 0.05, s
    assert 0.9 < float(s1) < 1.1 and 0.9 < float(s["ST"].sel(factor=sole)) < 1.1, s
    cli = hmco_cli("sensitivity", out, "--metric", "var:n_updates")
    assert cli.returncode == 0 and sole in cli.stdout and inert in cli.stdout, cli.stderr
