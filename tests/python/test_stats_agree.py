"""`hmco summarize FILE --csv OUT` (C++) and `hmco.summary(hmco.load(FILE))` (Python, an xarray.Dataset)
report the same numbers: every column of the CSV is compared with its variable of the Dataset, cell
by cell, counts and texts exactly, the rest to 1e-12 relative. The definitions both follow are stated
in analysis/summary/summarize.hpp and hmco.cell_summary's docstring (engine/MODEL.md §5a).

Files: every golden file data/golden/*.h5 (unchanged), variants of them written to tmp_path
(hmco_testfiles.variant) with diverged and pending runs and final angles exactly half a turn from
β, which the golden files do not contain, and fresh runs of the claim-testing sweeps (studies/sweeps).

Bands: the joystick band of both sides must equal `tol_deg` of every claim of
data/thesis_reference.toml (its one source); the gain bands must equal each other.

The `hmco` program comes from the environment variable HMCO_EXE (set by tests/python/CMakeLists.txt
for ctest); without it the tests that need the program skip.
"""
import csv
import glob
import math
import os
import subprocess
import tomllib

import numpy as np
import pytest

pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")
pytest.importorskip("scipy")

import hmco  # noqa: E402
import hmco_testfiles  # noqa: E402
from hmco import stats  # noqa: E402
from hmco.scenarios import joystick  # noqa: E402

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
GOLDEN = sorted(os.path.basename(p)[:-3] for p in glob.glob(os.path.join(REPO, "data", "golden", "*.h5")))
REFERENCE = os.path.join(REPO, "data", "thesis_reference.toml")
REL = 1e-12
EXE = os.environ.get("HMCO_EXE", "")
needs_exe = pytest.mark.skipif(not (EXE and os.access(EXE, os.X_OK)),
                               reason="HMCO_EXE (the hmco program) is not set; ctest sets it")


# ------------------------------------------------------------------------------------------------
# Running the C++ summary and comparing it with hmco.summary.

def summarize_csv(path, tmp_path):
    """(header, rows as dicts) of `hmco summarize path --csv`."""
    out = tmp_path / (os.path.basename(str(path)) + ".csv")
    if out.exists():
        out.unlink()
    done = subprocess.run([EXE, "summarize", str(path), "--csv", str(out)], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, f"hmco summarize {path}: exit {done.returncode}\n{done.stderr}"
    with open(out, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [dict(zip(header, r, strict=True)) for r in reader]
    return header, rows


def number(text):
    return math.nan if text == "n/a" else float(text)


def summary_value(s, column, cell):
    """The value of `hmco summarize`'s CSV `column` for `cell` in the summary Dataset s (the mapping
    hmco.cell_summary's docstring states): a variable of that name, a parameter's column <p>_<field>
    in theta_final_<field> at that parameter (its units in param_units), or an attribute."""
    if column in s.variables:
        return s[column].values[cell] if s[column].dims == ("cell",) else s[column].values
    for p, name in enumerate(str(n) for n in s["param_name"].values):
        field = column[len(name) + 1:] if column.startswith(name + "_") else None
        if field == "units":
            return s["param_units"].values[p]
        if field is not None and f"theta_final_{field}" in s:
            return s[f"theta_final_{field}"].values[cell, p]
    if column in s.attrs:
        return s.attrs[column]
    raise AssertionError(f"hmco summarize's column {column!r} is not in hmco.summary")


def scale_of(*values):
    finite = [abs(float(v)) for v in values if math.isfinite(float(v))]
    return max(finite) if finite else None


def compare_summary(path, header, rows, s):
    """Every CSV column against hmco.summary, cell by cell: texts and counts exactly (n/a ↔ NaN for a
    count that may be absent), every other number to REL relative. Returns the mismatches."""
    bad = []
    for cell, row in enumerate(rows):
        for col in header:
            text, value = row[col], summary_value(s, col, cell)
            if isinstance(value, str):
                ok = text == value
            elif np.issubdtype(np.asarray(value).dtype, np.integer) or col.startswith("winding_"):
                ok = (text == "n/a") if math.isnan(float(value)) else (text != "n/a" and int(text) == value)
            else:
                a, b = number(text), float(value)
                scale = max(abs(a), abs(b))
                if col.endswith(("_ci_low", "_ci_high", "_iqr")):
                    # The t quantile is the one number not computed by identical operations (scipy vs
                    # the C++ bisection, both ~1e-15): bounds relative to the interval's magnitude;
                    # an IQR relative to its quartiles.
                    stem = col.rsplit("_", 2 if col.endswith(("_ci_low", "_ci_high")) else 1)[0]
                    pair = ("ci_low", "ci_high") if col.endswith(("_ci_low", "_ci_high")) else ("q1", "q3")
                    scale = scale_of(*(summary_value(s, f"{stem}_{f}", cell) for f in pair)) or scale
                elif col in ("within_low", "within_high"):
                    scale = 1.0  # shares: z = Φ⁻¹(0.975) on both
                ok = (math.isnan(a) and math.isnan(b)) if math.isnan(a) or math.isnan(b) else \
                    (a == b or abs(a - b) <= REL * scale)
            if not ok:
                bad.append(f"  {col} cell {cell}: hmco summarize {text!r}, hmco.summary {value!r}")
    return bad


def compare_file(path, tmp_path):
    """Runs both sides on `path`, asserts every CSV column agrees; returns (csv rows, hmco.summary)."""
    header, rows = summarize_csv(path, tmp_path)
    ds = hmco.load(path)
    s = hmco.summary(ds)
    assert len(rows) == s.sizes["cell"] == hmco.n_cells(ds)
    bad = compare_summary(path, header, rows, s)
    assert not bad, f"{path}: C++ and Python differ:\n" + "\n".join(bad)
    return rows, s


# ------------------------------------------------------------------------------------------------
# The golden files.

def test_golden_files_exist():
    assert {"joystick_tiny", "joystick_fail", "seesaw_tiny", "seesaw_duo_tiny"} <= set(GOLDEN)


@needs_exe
@pytest.mark.parametrize("name", GOLDEN)
def test_golden_file_cpp_and_python_agree(name, tmp_path):
    path = hmco_testfiles.golden(name)
    before = hmco_testfiles.file_crc(path)
    rows, s = compare_file(path, tmp_path)
    assert hmco_testfiles.file_crc(path) == before  # the golden file is only read
    assert (s["optimum"] != "none").all()  # every golden file has an analytic optimum


# ------------------------------------------------------------------------------------------------
# The bands: one source (data/thesis_reference.toml), one constant per side.

def reference_tol_deg():
    with open(REFERENCE, "rb") as f:
        claims = tomllib.load(f)["claim"]
    return {c["id"]: c["rule"]["tol_deg"] for c in claims if "tol_deg" in c.get("rule", {})}


def test_python_angle_band_is_the_reference_tol_deg():
    tols = reference_tol_deg()
    assert tols, "data/thesis_reference.toml has no claim with tol_deg"
    assert all(v == stats.ANGLE_TOL_DEG for v in tols.values()), (
        f"hmco.stats.ANGLE_TOL_DEG = {stats.ANGLE_TOL_DEG}, thesis_reference.toml tol_deg: {tols}")
    assert stats.ANGLE_TOL_RAD == stats.ANGLE_TOL_DEG / stats.DEG_PER_RAD


@needs_exe
def test_cpp_bands_are_the_reference_and_python_constants(tmp_path):
    (tol,) = set(reference_tol_deg().values())
    _, joy = summarize_csv(hmco_testfiles.golden("joystick_tiny"), tmp_path)
    _, see = summarize_csv(hmco_testfiles.golden("seesaw_tiny"), tmp_path)
    for row in joy + see:
        assert float(row["settle_angle_tol_deg"]) == tol == stats.ANGLE_TOL_DEG
        assert float(row["settle_gain_rel"]) == stats.SETTLE_GAIN_REL
        assert float(row["settle_gain_abs"]) == stats.SETTLE_GAIN_ABS
    assert all(float(r["tolerance"]) == tol for r in joy)                 # the "within" band [deg]
    assert all(float(r["tolerance"]) == stats.GAIN_TOL_REL for r in see)  # relative gain band


# ------------------------------------------------------------------------------------------------
# Variants with what the golden files lack: diverged and pending runs, half turns.

def rad_for(d, beta):
    """A double x with x·DEG_PER_RAD − beta == d exactly."""
    x = (beta + d) / stats.DEG_PER_RAD
    for _ in range(64):
        got = x * stats.DEG_PER_RAD - beta
        if got == d:
            return x
        x = float(np.nextafter(x, math.inf if got < d else -math.inf))
    raise AssertionError(f"no double gives d = {d!r}")



ABOVE_180 = float(np.nextafter(180.0, 200.0))


def joystick_mutation(f):
    # cell 0 (β = 10°): half turns d = 180, −180, 540, just above 180; a diverged run whose θ is near β
    # (in no statistic all the same); a pending run. cell 1: every run diverged but one.
    for run, d in ((0, 180.0), (1, -180.0), (2, 540.0), (3, ABOVE_180)):
        hmco_testfiles.set_final(f, run, [rad_for(d, 10.0)])
    hmco_testfiles.set_final(f, 4, [rad_for(0.5, 10.0)])
    f["status"][4] = 3
    hmco_testfiles.make_pending(f, 5)
    for run in range(8, 15):
        f["status"][run] = 3


@needs_exe
def test_diverged_pending_and_half_turns_agree(tmp_path):
    path = hmco_testfiles.variant(hmco_testfiles.golden("joystick_tiny"), tmp_path / "joy.h5", joystick_mutation)
    rows, s = compare_file(path, tmp_path)
    c0, c1 = s.isel(cell=0), s.isel(cell=1)
    assert (c0["runs"], c0["diverged"], c0["pending"]) == (8, 1, 1)
    # kept: the 4 half turns and runs 6, 7 (near β): k = 0 (d = 180), −1 (d = −180), +1 (540, above 180).
    assert c0["winding_minus_1"] == 1 and c0["winding_plus_1"] == 2
    assert c0["winding_0"] == 3 and c0["winding_other"] == 0
    assert c0["error_n"] == 6
    # within: of the 6 kept runs the two near β; the diverged run at 0.5° counts nowhere (MODEL.md §5a).
    assert (c0["within_hits"], c0["within_n"]) == (2, 6)
    assert c0["settle_updates_n"] == c0["theta_final_n"].sel(param=0) == 6
    assert (c1["diverged"], c1["error_n"], c1["within_n"]) == (7, 1, 1)
    assert math.isnan(c1["theta_final_ci_low"].sel(param=0))  # one kept run: no interval


def seesaw_mutation(f):
    f["status"][0] = 3
    hmco_testfiles.make_pending(f, 7)
    for run in range(6, 12):  # cell 1: all diverged or pending
        if run != 7:
            f["status"][run] = 3


@needs_exe
def test_seesaw_with_diverged_and_pending_agrees(tmp_path):
    path = hmco_testfiles.variant(hmco_testfiles.golden("seesaw_tiny"), tmp_path / "see.h5", seesaw_mutation)
    rows, s = compare_file(path, tmp_path)
    assert (s["error_n"][0], s["within_n"][0]) == (5, 5)
    assert (s["error_n"][1], s["within_n"][1], s["pending"][1]) == (0, 0, 1)
    assert rows[1]["within_share"] == "n/a" and rows[1]["settle_updates_median"] == "n/a"
    assert s["optimum_value"][1] == s["optimum_value"][0] == 2.0 * math.sqrt(10.0)
    assert all(r["machine.kd_mean"] == "n/a" for r in rows[1:])


@needs_exe
def test_duo_with_a_diverged_run_agrees(tmp_path):
    def mutate(f):
        f["status"][5] = 3
    path = hmco_testfiles.variant(hmco_testfiles.golden("seesaw_duo_tiny"), tmp_path / "duo.h5", mutate)
    _, s = compare_file(path, tmp_path)
    assert (s["error_n"][1], s["within_n"][1]) == (3, 3)


# ------------------------------------------------------------------------------------------------
# Pieces of the definitions that need no program.

def test_half_turns_round_toward_minus_infinity():
    k, wrap = stats.wind_deg(np.array([180.0, -180.0, 540.0, -540.0, ABOVE_180, 179.0, -181.0]))
    np.testing.assert_array_equal(k, [0, -1, 1, -2, 1, 0, -1])
    np.testing.assert_array_equal(wrap[:4], [180.0, 180.0, 180.0, 180.0])
    assert -180.0 < wrap[4] < -179.9
    np.testing.assert_array_equal(stats.wrap_deg([180.0, -180.0]), [180.0, 180.0])
    assert stats.winding(math.pi, 0.0) == 0 and stats.winding(-math.pi, 0.0) == -1


def test_quantiles_and_t_interval_definitions():
    x = [16.0, 1.0, 8.0, 2.0, 4.0]
    loc = stats.locate(x)
    assert (loc["q1"], loc["median"], loc["q3"]) == (2.0, 4.0, 8.0)
    np.testing.assert_allclose([loc["q1"], loc["median"], loc["q3"]], np.quantile(x, [0.25, 0.5, 0.75]), rtol=1e-15)
    # t quantiles to ~1e-15 (mpmath values; scipy 1.10's t.ppf(0.95, 30) is 1.69726089436, off by 5e-9).
    assert abs(stats.t_quantile(0.95, 30) - 1.6972608865939587) <= 4e-15
    assert abs(stats.t_quantile(0.995, 10) - 3.1692726726169512) <= 4e-15
    assert stats.t_quantile(0.025, 3) == -stats.t_quantile(0.975, 3)
    p, lo, hi = stats.wilson(0, 5)
    assert (p, lo) == (0.0, 0.0) and stats.wilson(5, 5)[2] == 1.0


@needs_exe
def test_a_task_that_changes_agrees(tmp_path):
    # A step and a drift of β (engine/MODEL.md §6.5): both sides judge each run against the β after its
    # last update; runs cut short by the episode budget (status budget) end before the change is complete.
    study = tmp_path / "change.toml"
    study.write_text('[study]\nname = "change"\nreplicates = 6\n[scenario]\nkind = "joystick"\ntwist_deg = 10.0\n'
                     'twist_change_deg = 60.0\ntwist_change_update = 3\n[[agents]]\nname = "machine"\n'
                     '[learning]\nn_min = 10\nn_max = 20\nmax_updates = 12\n'
                     '[sweep]\n"scenario.twist_change_span" = [1, 6]\n"learning.max_episodes" = [60, 1000000]\n')
    out = tmp_path / "change.h5"
    subprocess.run([EXE, "run", str(study), "-o", str(out), "-q"], check=True, capture_output=True, timeout=300)
    ds = hmco.load(str(out))
    n = ds["n_updates"].values
    want = 10.0 + 60.0 * np.clip((n - 3 + 1) / ds["twist_change_span_run"].values, 0, 1)
    np.testing.assert_array_equal(joystick.joystick_beta_deg(ds), want)
    assert (n < 8).any() and (n == 12).any(), "the study should hold budget-cut and full runs"
    compare_file(out, tmp_path)


@needs_exe
def test_an_adapting_joystick_human_is_part_of_the_correction(tmp_path):
    # The optimum is θ + x = β (engine/MODEL.md §6.4): both sides judge θ_final + x_final against β.
    out = tmp_path / "human.h5"
    subprocess.run([EXE, "run", os.path.join(REPO, "studies", "beyond", "joystick_adapting_human.toml"), "-o",
                    str(out), "-q", "--set", "study.replicates=4", "--set", "learning.max_updates=20",
                    "--set", 'sweep."learning.alpha0"=[0.9]', "--set", 'sweep."human.rate_slow"=[0.05]'],
                   check=True, capture_output=True, timeout=300)
    ds = hmco.load(str(out))
    x = ds["human_x_final"].values  # the joystick human's declared output (FORMAT.md §4a)
    adapting = np.isfinite(x)
    assert adapting.any() and (~adapting).any()
    err, _ = joystick.joystick_errors(ds)
    d = ds["theta_final"].values[:, 0] * stats.DEG_PER_RAD + np.where(adapting, x, 0) * stats.DEG_PER_RAD \
        - joystick.joystick_beta_deg(ds)
    np.testing.assert_allclose(err, stats.wind_deg(d)[1], rtol=0, atol=1e-9)
    compare_file(out, tmp_path)


BANDIT_PLUGIN = os.environ.get("HMCO_BANDIT_PLUGIN", "")


@needs_exe
@pytest.mark.skipif(not os.path.isfile(BANDIT_PLUGIN),
                    reason="HMCO_BANDIT_PLUGIN (tests/scenarios' bandit as a plugin) is not set; ctest sets it")
def test_a_plugin_scenario_agrees_on_the_generic_statistics(tmp_path):
    # A scenario neither side knows (the bandit, run through `hmco --plugin`; read without it): no
    # optimum, no seesaw statistics, the final return and steps over the kept runs (summarize.hpp).
    out = tmp_path / "bandit.h5"
    subprocess.run([EXE, "--plugin", BANDIT_PLUGIN, "run", os.path.join(REPO, "tests", "plugins", "data", "bandit.toml"),
                    "-o", str(out), "-q", "--set", 'sweep."learning.alpha0"=[0.25, 0.5]'],
                   check=True, capture_output=True, timeout=300, env={k: v for k, v in os.environ.items()
                                                                      if k != "HMCO_PLUGINS"})
    rows, s = compare_file(out, tmp_path)
    assert (s["optimum"] == "none").all() and (s["return_final_n"] == 8).all() and (s["steps_n"] == 8).all()
    assert not {"zeta_final_median", "kd_star", "beta_deg"} & set(s.variables)
    assert ((-0.5 < s["return_final_median"]) & (s["return_final_median"] < 0)).all()  # −Σ = −0.25 at the optimum


@needs_exe
@pytest.mark.parametrize("study", ["twist_sweep", "seesaw_sensitivity"])
def test_a_fresh_sweep_agrees(study, tmp_path):
    # A claim-testing sweep run now (few replicates and updates): many cells, every sweep axis as a
    # coordinate of the summary, the same numbers on both sides.
    out = tmp_path / f"{study}.h5"
    subprocess.run([EXE, "run", os.path.join(REPO, "studies", "sweeps", f"{study}.toml"), "-o", str(out), "-q",
                    "--set", "study.replicates=3", "--set", "learning.max_updates=15"],
                   check=True, capture_output=True, timeout=300)
    rows, s = compare_file(out, tmp_path)
    ds = hmco.load(str(out))
    axes = hmco.sweep_axes(ds)
    assert len(axes) >= 2 and s.sizes["cell"] == hmco.n_cells(ds) > 4
    for a in axes:  # a coordinate on cell, holding the file's values
        assert a in s.coords and s[a].dims == ("cell",)
        np.testing.assert_array_equal(s[a].values, ds[a].values)
    assert int(s["runs"].sum()) == ds.sizes["run"]
    # A sweep is a product of its axes: the summary unstacks into that grid, each cell once.
    grid = s[["runs"]].drop_vars("cell").set_index(cell=axes).unstack("cell", fill_value=-1)
    assert grid["runs"].shape == tuple(len(set(ds[a].values.tolist())) for a in axes)
    assert int(grid["runs"].sum()) == ds.sizes["run"] and (grid["runs"] > 0).all()


@needs_exe
def test_a_twist_field_without_optimum_agrees(tmp_path):
    # A sweep over the twist field: the uniform cell is judged against β, the others have no analytic
    # optimum (no error, no share, winding counts n/a) — per cell, on both sides.
    study = tmp_path / "field.toml"
    study.write_text('[study]\nname = "field"\nreplicates = 4\n[scenario]\nkind = "joystick"\ntwist_deg = 30.0\n'
                     '[[agents]]\nname = "machine"\npolicy = "rbf"\nrbf_grid = 2\n'
                     '[learning]\nn_min = 10\nn_max = 20\nmax_updates = 8\n'
                     '[sweep]\n"scenario.twist_field" = ["vortex", "uniform", "linear_x"]\n')
    out = tmp_path / "field.h5"
    subprocess.run([EXE, "run", str(study), "-o", str(out), "-q"], check=True, capture_output=True, timeout=300)
    rows, s = compare_file(out, tmp_path)
    assert s["optimum"].values.tolist() == ["none", "twist", "none"]
    assert s["within_n"].values.tolist() == [0, 4, 0] and s["error_n"].values.tolist() == [0, 4, 0]
    assert np.isnan(s["winding_0"][[0, 2]]).all() and s["winding_0"][1] >= 0
    assert np.isnan(s["optimum_value"][[0, 2]]).all() and s["optimum_value"][1] == 30.0
