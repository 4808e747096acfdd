"""`hmco summarize FILE --csv OUT` (C++) and `hmco.stats.cell_table(hmco.load(FILE))` (Python) report
the same numbers: every column of the CSV is compared, counts and texts exactly, the rest to 1e-12
relative. The definitions both follow are stated in analysis/summary/summarize.hpp and the
hmco.stats docstring (engine/MODEL.md §5a).

Files: every golden file data/golden/*.h5 (unchanged), and variants of them written to tmp_path
(hmco_testfiles.variant) with diverged and pending runs and final angles exactly half a turn from
β, which the golden files do not contain.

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
# Running the C++ summary and comparing it with cell_table.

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


class Compare:
    """Collects every mismatch of one file (column, cell, C++ text, Python value) and the columns used."""

    def __init__(self, path):
        self.path = path
        self.bad = []
        self.used = set()

    def _take(self, row, col):
        self.used.add(col)
        return row[col]

    def exact_int(self, row, col, value):
        text = self._take(row, col)
        if value is None:
            ok = text == "n/a"
        else:
            ok = text != "n/a" and int(text) == int(value)
        if not ok:
            self.bad.append((col, row["cell"], text, value))

    def text(self, row, col, value):
        text = self._take(row, col)
        if text != str(value):
            self.bad.append((col, row["cell"], text, value))

    def real(self, row, col, value, scale=None):
        """Equal to REL relative (of `scale`, default the larger magnitude); NaN ↔ "n/a"."""
        a, b = number(self._take(row, col)), float(value)
        if math.isnan(a) or math.isnan(b):
            ok = math.isnan(a) and math.isnan(b)
        else:
            s = max(abs(a), abs(b)) if scale is None else scale
            ok = a == b or abs(a - b) <= REL * s
        if not ok:
            self.bad.append((col, row["cell"], row[col], value))

    def check(self, header):
        unused = [c for c in header if c not in self.used]
        assert not unused, f"{self.path}: CSV columns not compared with cell_table: {unused}"
        assert not self.bad, f"{self.path}: C++ and Python differ:\n" + "\n".join(
            f"  {col} cell {cell}: hmco summarize {cpp!r}, cell_table {py!r}" for col, cell, cpp, py in self.bad)


def scale_of(*values):
    finite = [abs(v) for v in values if math.isfinite(v)]
    return max(finite) if finite else None


def compare_file(path, tmp_path):
    """Runs both sides on `path`, asserts every CSV column agrees; returns (csv rows, cell_table)."""
    header, rows = summarize_csv(path, tmp_path)
    ds = hmco.load(path)
    table = stats.cell_table(ds, B=20)
    assert len(rows) == len(table) == hmco.n_cells(ds)
    cmp = Compare(str(path))
    names = [str(n) for n in ds["param_name"].values]
    for row, t in zip(rows, table):
        cmp.exact_int(row, "cell", t["cell"])
        for axis, value in t["axes"].items():
            if isinstance(value, str):
                cmp.text(row, axis, value)
            else:
                cmp.real(row, axis, value)
        cmp.exact_int(row, "runs", t["runs"])
        for label in ("converged", "max_updates", "budget", "diverged", "pending"):
            cmp.exact_int(row, label, t["status"].get(label, 0))
        for name in names:
            e = t["params"][name]
            cmp.text(row, f"{name}_units", e["unit"])
            cmp.exact_int(row, f"{name}_n", e["n"])
            for key in ("mean", "median", "q1", "q3"):
                cmp.real(row, f"{name}_{key}", e[key])
            cmp.real(row, f"{name}_iqr", e["q3"] - e["q1"], scale_of(e["q1"], e["q3"]))
            # The t quantile is the one number not computed by identical operations (scipy vs the
            # C++ bisection, both ~1e-15): compare the bounds relative to the interval's magnitude.
            ci = scale_of(e["ci_low"], e["ci_high"])
            cmp.real(row, f"{name}_ci_low", e["ci_low"], ci)
            cmp.real(row, f"{name}_ci_high", e["ci_high"], ci)
        cmp.text(row, "optimum", t["optimum"])
        cmp.real(row, "optimum_value", t["optimum_value"])
        for key in ("mean", "median", "q1", "q3"):
            cmp.real(row, f"error_{key}", t["error"][key])
        w = t["winding"]
        for col, key in (("winding_0", "0"), ("winding_plus_1", "+1"), ("winding_minus_1", "-1"),
                         ("winding_other", "other")):
            cmp.exact_int(row, col, None if w is None else w[key])
        cmp.real(row, "tolerance", t["tolerance"])
        cmp.exact_int(row, "within_hits", t["within"]["hits"])
        cmp.exact_int(row, "within_n", t["within"]["n"])
        cmp.real(row, "within_share", t["within"]["share"])
        cmp.real(row, "within_low", t["within"]["low"], 1.0)   # shares: z = Φ⁻¹(0.975) on both
        cmp.real(row, "within_high", t["within"]["high"], 1.0)
        for col, key in (("settle_updates", "settle_update"), ("settle_episodes", "settle_episodes")):
            for q in ("median", "q1", "q3"):
                cmp.real(row, f"{col}_{q}", t[key][q])
        if "return_final" in t:  # a scenario without statistics of its own: the generic ones
            for col in ("return_final", "steps"):
                for q in ("mean", "median", "q1", "q3"):
                    cmp.real(row, f"{col}_{q}", t[col][q])
        bands = t["settle_tolerance"]
        cmp.real(row, "settle_angle_tol_deg", bands["angle_deg"])
        cmp.real(row, "settle_gain_rel", bands["gain_rel"])
        cmp.real(row, "settle_gain_abs", bands["gain_abs"])
    cmp.check(header)
    return rows, table


# ------------------------------------------------------------------------------------------------
# The golden files.

def test_golden_files_exist():
    assert {"joystick_tiny", "joystick_fail", "seesaw_tiny", "seesaw_duo_tiny"} <= set(GOLDEN)


@needs_exe
@pytest.mark.parametrize("name", GOLDEN)
def test_golden_file_cpp_and_python_agree(name, tmp_path):
    path = hmco_testfiles.golden(name)
    before = hmco_testfiles.file_crc(path)
    rows, table = compare_file(path, tmp_path)
    assert hmco_testfiles.file_crc(path) == before  # the golden file is only read
    assert all(r["optimum"] != "none" for r in table)  # every golden file has an analytic optimum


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
    rows, table = compare_file(path, tmp_path)
    c0, c1 = table
    assert (c0["runs"], c0["status"]["diverged"], c0["status"]["pending"]) == (8, 1, 1)
    # kept: the 4 half turns and runs 6, 7 (near β): k = 0 (d = 180), −1 (d = −180), +1 (540, above 180).
    assert c0["winding"]["-1"] == 1 and c0["winding"]["+1"] == 2
    assert c0["winding"]["0"] == 3 and c0["winding"]["other"] == 0
    assert c0["error"]["n"] == 6
    # within: of the 6 kept runs the two near β; the diverged run at 0.5° counts nowhere (MODEL.md §5a).
    assert (c0["within"]["hits"], c0["within"]["n"]) == (2, 6)
    assert c0["settle_update"]["n"] == c0["params"]["machine.theta"]["n"] == 6
    assert (c1["status"]["diverged"], c1["error"]["n"], c1["within"]["n"]) == (7, 1, 1)
    assert math.isnan(c1["params"]["machine.theta"]["ci_low"])  # one kept run: no interval


def seesaw_mutation(f):
    f["status"][0] = 3
    hmco_testfiles.make_pending(f, 7)
    for run in range(6, 12):  # cell 1: all diverged or pending
        if run != 7:
            f["status"][run] = 3


@needs_exe
def test_seesaw_with_diverged_and_pending_agrees(tmp_path):
    path = hmco_testfiles.variant(hmco_testfiles.golden("seesaw_tiny"), tmp_path / "see.h5", seesaw_mutation)
    rows, table = compare_file(path, tmp_path)
    assert (table[0]["error"]["n"], table[0]["within"]["n"]) == (5, 5)
    assert (table[1]["error"]["n"], table[1]["within"]["n"], table[1]["status"]["pending"]) == (0, 0, 1)
    assert rows[1]["within_share"] == "n/a" and rows[1]["settle_updates_median"] == "n/a"
    assert table[1]["optimum_value"] == table[0]["optimum_value"] == 2.0 * math.sqrt(10.0)
    assert all(r["machine.kd_mean"] == "n/a" for r in rows[1:])


@needs_exe
def test_duo_with_a_diverged_run_agrees(tmp_path):
    def mutate(f):
        f["status"][5] = 3
    path = hmco_testfiles.variant(hmco_testfiles.golden("seesaw_duo_tiny"), tmp_path / "duo.h5", mutate)
    _, table = compare_file(path, tmp_path)
    assert (table[1]["error"]["n"], table[1]["within"]["n"]) == (3, 3)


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
    rows, table = compare_file(out, tmp_path)
    for t in table:
        assert t["optimum"] == "none" and t["return_final"]["n"] == 8 and t["steps"]["n"] == 8
        assert "zeta_final" not in t and "kd_star" not in t and "beta_deg" not in t
        assert -0.5 < t["return_final"]["median"] < 0  # −Σ = −0.25 at the optimum
