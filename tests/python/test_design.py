"""[design] studies through the hmco program (studies/config/design_config.hpp, analysis/results/FORMAT.md
§4.3): the unscrambled Sobol' points are exactly scipy's, Saltelli's A/B/AB_i blocks come from a
2d-dimensional scipy sequence, and the file is the same for any threads, lanes and shards.

Input: HMCO_EXE (set by ctest); scipy (Debian python3-scipy) for the sequence comparisons."""
import os
import subprocess

import numpy as np
import pytest

from python_study_files import EXE, needs_exe

h5py = pytest.importorskip("h5py")

# Float keys of a joystick study whose range holds [0, 1]: with low = 0, high = 1 (linear) a factor's
# value is the design's unit-cube coordinate exactly. Sorted, as the factors are ordered.
UNIT_KEYS = sorted(["scenario.twist_deg", "scenario.twist_deg_end", "scenario.human_noise_deg",
                    "agents.machine.init.theta_deg", "learning.lm_lambda0", "learning.grad_rel_tol"])


def study_text(method, samples, keys, extra=""):
    ranges = "".join(f'"{k}" = {{ low = 0.0, high = 1.0 }}\n' for k in keys)
    return (f'[study]\nreplicates = 2\n[scenario]\nkind = "joystick"\nhorizon = 5\n[learning]\nmax_updates = 2\n'
            f'n_min = 2\nn_max = 4\n{extra}[design]\nmethod = "{method}"\nsamples = {samples}\n'
            f'[design.ranges]\n{ranges}')


def run(tmp_path, text, out, *args):
    study = tmp_path / "study.toml"
    study.write_text(text)
    r = subprocess.run([EXE, "run", str(study), "-q", "-o", str(out), *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out


def factor_matrix(path):
    with h5py.File(path, "r") as f:
        factors = f.attrs["design_factors"].split()
        keys = [f[v].attrs["config_key"] for v in factors]
        keys = [k.decode() if isinstance(k, bytes) else str(k) for k in keys]
        return keys, np.stack([f[v][...] for v in factors], axis=1), f["design_point"][...]


@needs_exe
def test_unscrambled_sobol_points_are_scipys(tmp_path):
    qmc = pytest.importorskip("scipy.stats.qmc")
    keys, x, point = factor_matrix(run(tmp_path, study_text("sobol", 64, UNIT_KEYS), tmp_path / "s.h5"))
    assert keys == UNIT_KEYS
    want = qmc.Sobol(len(UNIT_KEYS), scramble=False).random(64)
    assert np.array_equal(x, want)  # exactly: both are k / 2^30
    assert point.tolist() == list(range(64))


@needs_exe
def test_saltelli_blocks_come_from_a_2d_scipy_sequence(tmp_path):
    qmc = pytest.importorskip("scipy.stats.qmc")
    keys = UNIT_KEYS[:3]
    n, d = 16, len(keys)
    _, x, point = factor_matrix(run(tmp_path, study_text("saltelli", n, keys), tmp_path / "s.h5"))
    base = qmc.Sobol(2 * d, scramble=False).random(n)
    a, b = base[:, :d], base[:, d:]
    blocks = [a, b]
    for i in range(d):
        ab = a.copy()
        ab[:, i] = b[:, i]
        blocks.append(ab)
    assert np.array_equal(x, np.concatenate(blocks))
    assert point.tolist() == list(range(n * (d + 2)))


def file_content(path):
    """Every dataset and root attribute but those that say how and when the file was made."""
    skip = {"threads", "lanes", "wall_seconds", "created_utc", "command_line", "shard"}
    with h5py.File(path, "r") as f:
        data = {k: f[k][...].tobytes() if f[k].dtype.kind != "O" else f[k].asstr()[...].tolist() for k in f}
        attrs = {k: str(v) for k, v in f.attrs.items() if k not in skip}
    return data, attrs


@needs_exe
@pytest.mark.parametrize("method, extra", [("sobol", "scramble = true\nseed = 5\n"), ("lhs", "seed = 2\n"),
                                           ("morris", "levels = 6\n"), ("random", "")])
def test_the_same_file_for_any_threads_lanes_and_shards(tmp_path, method, extra):
    text = study_text(method, 12, UNIT_KEYS[:3]).replace("[design.ranges]", extra + "[design.ranges]")
    text += '[sweep]\n"learning.update" = ["lm", "sga"]\n'
    one = run(tmp_path, text, tmp_path / "one.h5", "--threads", "1", "--lanes", "1")
    two = run(tmp_path, text, tmp_path / "two.h5", "--threads", "2", "--lanes", "5")
    shards = [run(tmp_path, text, tmp_path / f"shard{i}.h5", "--shard", f"{i}/3", "--threads", "2") for i in range(3)]
    merged = tmp_path / "merged.h5"
    r = subprocess.run([EXE, "merge", *map(str, shards), "-o", str(merged)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    reference = file_content(one)
    assert reference[1]["design_method"] == method
    for other in (two, merged):
        assert file_content(other) == reference, other


@needs_exe
def test_hmco_plan_counts_the_points(tmp_path):
    study = tmp_path / "p.toml"
    study.write_text(study_text("saltelli", 8, UNIT_KEYS[:4]) + '[sweep]\n"learning.update" = ["lm", "sga"]\n')
    r = subprocess.run([EXE, "plan", str(study)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "design saltelli (fastest): 48 points per sweep cell" in r.stdout
    assert "cells: 96 (2 sweep cells × 48 design points)" in r.stdout


@needs_exe
def test_bad_design_is_a_usage_error_naming_the_key(tmp_path):
    study = tmp_path / "bad.toml"
    study.write_text(study_text("sobol", 8, ["learning.alpha0"]).replace("low = 0.0", "low = 0.0, scale = \"log\""))
    r = subprocess.run([EXE, "plan", str(study)], capture_output=True, text=True)
    assert r.returncode == 2
    assert 'design.ranges."learning.alpha0"' in r.stderr


@needs_exe
def test_hmco_load_sees_the_factors_as_cell_coordinates(tmp_path):
    import hmco

    path = run(tmp_path, study_text("lhs", 10, UNIT_KEYS[:2]), tmp_path / "l.h5")
    ds = hmco.load(path)
    for v in ds.attrs["design_factors"].split():
        assert v in ds.coords and ds[v].dims == ("cell",)
    assert (hmco.per_cell(ds, UNIT_KEYS[0]) == ds[ds.attrs["design_factors"].split()[0]].values).all()


def _set(name, index, value):
    def mutate(f):
        data = f[name][...]
        data[index] = value
        f[name][...] = data
    return mutate


def _attr(name, value):
    def mutate(f):
        f.attrs[name] = value
    return mutate


@needs_exe
@pytest.mark.parametrize("mutate, message", [
    (_set("twist_deg", 3, 1.5), "outside its range"),
    (_set("design_point", 2, 7), "variable 'design_point'"),
    (_attr("design_samples", np.int64(9)), "root attribute 'design_samples'"),
    (_attr("design_method", "lhs"), "root attribute 'design_method'"),
])
@pytest.mark.usefixtures("python_checks")  # the Python checks' messages; the C++ ones: the next test
def test_a_file_whose_design_disagrees_with_its_config_is_refused(tmp_path, mutate, message):
    import hmco
    from hmco_testfiles import variant

    good = run(tmp_path, study_text("sobol", 8, ["scenario.twist_deg", "learning.lm_lambda0"]), tmp_path / "g.h5")
    hmco.load(good)
    bad = variant(good, tmp_path / "bad.h5", mutate)
    with pytest.raises(hmco.FormatError, match=message):
        hmco.load(bad)


@needs_exe
@pytest.mark.parametrize("mutate, message", [
    (_set("twist_deg", 3, 0.25), "sweep axis 'twist_deg'"),
    (_set("design_point", 2, 7), "design_point of cell 2"),
    (_attr("design_seed", np.uint64(2)), "root attribute 'design_seed'"),
    (_attr("design_factors", "twist_deg"), "root attribute 'design_factors'"),
])
def test_the_cpp_readers_refuse_a_design_that_disagrees_with_its_config(tmp_path, mutate, message):
    from hmco_testfiles import variant

    good = run(tmp_path, study_text("sobol", 8, ["scenario.twist_deg", "learning.lm_lambda0"]), tmp_path / "g.h5")
    assert subprocess.run([EXE, "summarize", str(good)], capture_output=True).returncode == 0
    bad = variant(good, tmp_path / "bad.h5", mutate)
    r = subprocess.run([EXE, "summarize", str(bad)], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "does not match its own config_toml" in r.stderr and message in r.stderr, r.stderr


@needs_exe
def test_a_float_key_written_as_an_integer_literal_is_a_float_factor(tmp_path):
    # `twist_deg = 40` is a float key written without a decimal point: its design values are not whole,
    # and the file loads (the key's type comes from the key table, not from the literal).
    import hmco

    text = study_text("sobol", 8, ["scenario.twist_deg"]).replace('kind = "joystick"\n',
                                                                   'kind = "joystick"\ntwist_deg = 40\n')
    ds = hmco.load(run(tmp_path, text, tmp_path / "f.h5"))
    assert not np.all(np.mod(ds["twist_deg"].values, 1.0) == 0.0)


@needs_exe
@pytest.mark.usefixtures("python_checks")
def test_an_integer_factor_with_a_fraction_is_refused(tmp_path):
    import hmco
    from hmco.study import _core
    from hmco_testfiles import variant

    try:
        _core()
    except Exception:
        pytest.skip("the integer check needs the key table of hmco._core (HMCO_CORE)")
    text = study_text("sobol", 8, []).replace("[design.ranges]\n", '[design.ranges]\n"scenario.horizon" = { low = 2, high = 9 }\n')
    good = run(tmp_path, text, tmp_path / "g.h5")
    assert np.all(np.mod(hmco.load(good)["horizon"].values, 1.0) == 0.0)  # integer keys are rounded
    bad = variant(good, tmp_path / "bad.h5", _set("horizon", 3, 4.5))
    with pytest.raises(hmco.FormatError, match="not an integer"):  # the Python checks (python_checks)
        hmco.load(bad)
    os.environ["HMCO_PYTHON_CHECKS"] = "0"  # the C++ checks: the axis is not the one its config gives
    with pytest.raises(hmco.FormatError, match="sweep axis 'horizon' is .* in the file but"):
        hmco.load(bad)
