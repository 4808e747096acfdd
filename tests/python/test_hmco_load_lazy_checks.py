"""hmco.load checks the values of every per-run variable but status when they are read, a block of
runs at a time, in a reader process (hmco.run_blocks): a file whose only fault is such a value
opens, and every read that would show that value raises the FormatError the open would have
raised before; what the fault does not touch stays readable. Both check implementations (the
Python checks and the C++ structure checks with them) split the same way: test_load_checks_agree.py.
"""
import os
import signal

import numpy as np
import pytest

pytest.importorskip("h5py")
xr = pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")

import hmco  # noqa: E402
from hmco import check_values, run_blocks  # noqa: E402
from hmco.schema import H5_NAMES  # noqa: E402
import hmco_testfiles  # noqa: E402
from test_hmco_load_hostile import SMALL_CASES, SWEEP_CASES, _both, _set  # noqa: E402

# The hostile cases whose fault is a value checked when read, and the variable that holds it.
# (n_updates is checked when read too, but with every trace, and so at open in these joystick files
# of schema 2: their zeta, which the Dataset drops, is checked at open; a seesaw file's is below.)
LAZY = {"replicate": "replicate", "cell": "cell", "n_steps": "n_steps", "n_episodes": "n_episodes",
        "n_skipped_loops": "n_skipped_loops", "theta_nan": "theta", "theta_inf": "theta", "theta_after_n": "theta",
        "grad_after_n_updates": "grad", "sigma_after_n_updates": "sigma",
        "return_mean_after_n_updates": "return_mean", "n_loop_episodes_after_n_updates": "n_loop_episodes",
        "theta_final_differs": "theta_final", "theta_final_nan": "theta_final",
        "cell_out_of_range": "cell", "cell_negative": "cell", "pending_cell_out_of_range": "cell"}


def together(ds, bad):
    """What is checked with `bad`: theta_final with theta; every trace with n_updates, which says
    where it ends."""
    if bad == "n_updates":
        return [n for n in ds.data_vars if "update" in ds[n].dims or n == "theta_final"]
    return {"theta": ["theta_final"], "theta_final": ["theta"]}.get(bad, [])


CASES = [(c[0], c[1], c[2], None) for c in SMALL_CASES] + [(c[0], c[1], c[2], "joystick_tiny") for c in SWEEP_CASES]
# seesaw_tiny: 12 runs, 41 rows; its zeta is a declared output, so n_updates is checked when read.
SEESAW_U = 41
LAZY.update({"seesaw_n_updates": "n_updates", "seesaw_pending_n_updates": "n_updates", "seesaw_zeta": "zeta"})
CASES += [("seesaw_n_updates", _set("n_updates", 1, SEESAW_U), [f"variable 'n_updates' is {SEESAW_U} at run 1"],
           "seesaw_tiny"),
          ("seesaw_pending_n_updates", _both(_set("status", 0, -1), _set("n_updates", 0, -2)),
           ["variable 'n_updates' is -2 at pending run 0"], "seesaw_tiny"),
          ("seesaw_zeta", _set("zeta", (0, SEESAW_U - 1), 0.5), ["variable 'zeta' holds values at run 0"],
           "seesaw_tiny")]


@pytest.fixture(params=["python", "native"])
def checks(request, monkeypatch):
    """Both implementations of the checks at open (the native one only with hmco._core built)."""
    if request.param == "python":
        monkeypatch.setenv("HMCO_PYTHON_CHECKS", "1")
    elif hmco.reading.native_checks() is None:
        pytest.skip("hmco._core is not built")
    return request.param


def _raises(read, path, fragments):
    with pytest.raises(hmco.FormatError) as e:
        read()
    msg = str(e.value)
    assert msg.startswith(str(path)), msg
    if fragments is not None:
        for f in fragments:
            assert f in msg, msg


# Every read goes through one __getitem__ (hmco/checked_store.py), so the ways of reading are tested
# once per kind of variable (an integer per run, a per-update float, theta_final with theta, a trace
# checked with n_updates, a declared output) and every fault by the first and a repeated read: each
# reader process costs ~50 ms of CPU, and the full cross product was 100 CPU-s of the suite.
EVERY_READ = {"cell_negative", "theta_nan", "theta_final_nan", "seesaw_n_updates", "seesaw_zeta"}


@pytest.mark.parametrize("case, mutate, fragments, golden", [c for c in CASES if c[0] in LAZY],
                         ids=[c[0] for c in CASES if c[0] in LAZY])
def test_a_bad_value_is_refused_when_read(hostile, checks, case, mutate, fragments, golden):
    p = hostile(mutate, good=golden and hmco_testfiles.golden(golden))
    bad = LAZY[case]
    ds = hmco.load(p)  # opens: the fault is in a value checked when read
    messages = fragments if checks == "python" else None  # the messages are Python's either way; spelled once
    reads = [lambda: ds[bad].values, lambda: ds[bad].values]  # refused again: a failed block is not marked
    if case in EVERY_READ:
        reads += [lambda: ds[bad].mean().item(), lambda: ds.isel(run=slice(None, None, -1))[bad].values,
                  lambda: ds.load(), lambda: hmco.load(p, lazy=False), lambda: ds.to_netcdf()]
    for read in reads:
        _raises(read, p, messages)
    if case not in EVERY_READ:
        return
    for name in ds.data_vars:  # what the fault does not touch stays readable
        if name != bad and name not in together(ds, bad):
            np.asarray(ds[name].values)
    assert list(ds["status_label"].values[:2]) == [hmco.status_labels(ds)[int(s)] for s in ds["status"].values[:2]]


def test_the_cases_read_every_way_are_faults_of_this_file():
    assert EVERY_READ <= set(LAZY), EVERY_READ - set(LAZY)


@pytest.mark.parametrize("case, mutate, fragments, golden", [c for c in CASES if c[0] not in LAZY],
                         ids=[c[0] for c in CASES if c[0] not in LAZY])
def test_every_other_fault_is_refused_at_open(hostile, checks, case, mutate, fragments, golden):
    p = hostile(mutate, good=golden and hmco_testfiles.golden(golden))
    _raises(lambda: hmco.load(p), p, fragments if checks == "python" else None)


@pytest.fixture
def one_run_blocks(monkeypatch):
    """Blocks of one run each (for joystick_fail's rows), so that a read can miss the bad block."""
    monkeypatch.setattr(run_blocks, "_BLOCK_BYTES", 8)


def test_only_the_blocks_read_are_checked(monkeypatch, hostile, checks, one_run_blocks):
    p = hostile(_set("theta", (4, 2, 0), np.nan))
    ds = hmco.load(p)
    assert np.isfinite(ds["theta"][:4, 0].values).all() and np.isfinite(ds["theta"][5:, 0].values).all()
    assert np.isfinite(ds["theta_final"].isel(run=[7, 0, 3]).values).all()
    for read in (lambda: ds["theta"][4].values, lambda: ds["theta"].isel(run=[0, 4]).values,
                 lambda: ds["theta"][2:6:3].values, lambda: ds["theta_final"][-4].values,
                 lambda: ds["theta"].sel(run=4, update=0).values, lambda: ds["theta"].values):
        _raises(read, p, ["variable 'theta' is not finite at run 4, update 2"])
    def no_reader(*args, **kwargs):
        raise AssertionError("a checked block is checked again")

    monkeypatch.setattr(hmco.reader_process, "run", no_reader)  # the blocks checked stay checked
    assert np.isfinite(ds["theta"][[0, 1, 2, 3, 5, 6, 7], 0].values).all()


def test_dask_chunks_are_checked(hostile, checks):
    pytest.importorskip("dask")
    p = hostile(_set("grad", (4, 10, 0), 1.0))
    ds = hmco.load(p, chunks={"run": 2})
    assert np.isfinite(ds["theta"].values[:, 0]).all()
    _raises(lambda: ds["grad"].values, p, None)


def _segfault(*args):
    os.kill(os.getpid(), signal.SIGSEGV)


def test_values_are_first_read_in_a_reader_process(monkeypatch, small_result, checks):
    """What libhdf5 does with a block's chunks it does in the reader process first: a crash there is
    a FormatError here, and this process lives on."""
    ds = hmco.load(small_result)
    monkeypatch.setattr(check_values, "check_block", _segfault)
    _raises(lambda: ds["theta"].values, small_result, ["libhdf5 failed while parsing the file (signal 11"])
    np.asarray(ds["status"].values)
    monkeypatch.undo()
    assert np.isfinite(ds["theta"].values[:, 0]).all()


def test_a_file_replaced_after_load_is_not_read(tmp_path, small_result, checks):
    """The reader process reads the Dataset's own open file, not what the name points to now."""
    p = tmp_path / "r.h5"
    p.write_bytes(open(small_result, "rb").read())
    ds = hmco.load(p)
    (tmp_path / "new.h5").write_bytes(b"not a result file")
    os.replace(tmp_path / "new.h5", p)  # the file read is deleted: it has no name left
    xr.testing.assert_identical(ds.load(), hmco.load(small_result, lazy=False).assign_attrs(path=str(p)))


@pytest.fixture(scope="module")
def precise(tmp_path_factory):
    """A precision study's ragged file (analysis/results/FORMAT.md §4.4): cells of 60, 50, 50 runs."""
    import subprocess

    from python_study_files import EXE, REPO

    if not (EXE and os.access(EXE, os.X_OK)):
        pytest.skip("HMCO_EXE is not set")
    out = tmp_path_factory.mktemp("precision") / "precision.h5"
    study = os.path.join(REPO, "tests", "reliability", "data", "precision_study.toml")
    done = subprocess.run([EXE, "run", study, "-o", str(out), "-q", "--threads", "2"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return out


# Runs 110.. are cell 2's (60 + 50 before it): run 115 is its replicate 5, not 115 % 60 = 55, the
# value a cell-major file of 60 replicates per cell would hold there.
RAGGED_FAULTS = [("replicate", 115, 55, "variable 'replicate' is 55 at run 115, but must be its replicate by "
                  "cell_replicates (cell_replicates(cell) runs per cell)"),
                 ("replicate", 115, 4, "variable 'replicate' is 4 at run 115"),
                 ("cell", 115, 1, "variable 'cell' is 1 at run 115, but must be its cell by cell_replicates"),
                 ("theta", (150, 0, 0), np.nan, "variable 'theta' is not finite at run 150, update 0")]


@pytest.mark.parametrize("block_runs", [1, 7, 1000])  # a block within a cell, across cells' borders, whole
@pytest.mark.parametrize("name, at, value, fragment", RAGGED_FAULTS, ids=[f"{f[0]}-{f[2]}" for f in RAGGED_FAULTS])
def test_a_bad_value_in_a_late_cell_of_a_ragged_file_is_refused_when_read(monkeypatch, tmp_path, precise, checks,
                                                                           block_runs, name, at, value, fragment):
    import shutil

    import h5py

    p = tmp_path / "bad.h5"
    shutil.copy(precise, p)
    with h5py.File(p, "r+") as f:
        f[H5_NAMES.get(name, name)][at] = value  # the per-run cell is stored beside the dimension cell
        _, U, P = f["theta"].shape
    row = 8 * (U * P + P) if name == "theta" else 8  # bytes per run of the block (with theta_final)
    monkeypatch.setattr(run_blocks, "_BLOCK_BYTES", row * block_runs)
    ds = hmco.load(p, verify_checksum=False)  # opens: the fault is in a value checked when read
    assert ds["cell_replicates"].values.tolist() == [60, 50, 50]
    run = at if isinstance(at, int) else at[0]
    if block_runs < 110:  # the blocks before cell 2 hold the ragged layout's right values: read at
        for lo, hi in ((0, 3), (57, 63), (107, 110)):  # each border (runs 60, 110), not all 110 blocks
            np.asarray(ds[name][lo:hi].values)  # (with one-run blocks, one reader process each)
    for read in (lambda: ds[name][run].values, lambda: ds[name].values, lambda: ds.load(),
                 lambda: hmco.load(p, verify_checksum=False, lazy=False)):
        _raises(read, p, [fragment])


@pytest.mark.parametrize("block_runs", [1, 7, 1000])
def test_a_good_ragged_file_reads_whole_block_by_block(monkeypatch, precise, checks, block_runs):
    monkeypatch.setattr(run_blocks, "_BLOCK_BYTES", 8 * block_runs)
    ds = hmco.load(precise).load()
    counts = np.array([60, 50, 50])
    first = np.repeat(np.concatenate(([0], np.cumsum(counts)))[:-1], counts)
    np.testing.assert_array_equal(ds["cell"].values, np.repeat(np.arange(3), counts))
    np.testing.assert_array_equal(ds["replicate"].values, np.arange(counts.sum()) - first)
