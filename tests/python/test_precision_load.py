"""hmco.load of a precision study's file (analysis/results/FORMAT.md §4.4): ragged runs, cell-major,
cell_replicates per cell; both the C++ checks (hmco._core) and the Python ones accept it, place each
run in its cell, and refuse a file whose runs do not fit its cell_replicates; hmco.summary's within
share of each cell is the precision_estimate the rule stored."""
import os
import shutil
import subprocess

import numpy as np
import pytest

pytest.importorskip("h5py")
pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")

import hmco  # noqa: E402
from python_study_files import EXE, REPO, needs_exe  # noqa: E402

STUDY = os.path.join(REPO, "tests", "reliability", "data", "precision_study.toml")


@pytest.fixture(scope="module")
def precise(tmp_path_factory):
    out = tmp_path_factory.mktemp("precision") / "precision.h5"
    done = subprocess.run([EXE, "run", STUDY, "-o", str(out), "-q", "--threads", "2"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return str(out)


@pytest.fixture(params=["native", "python"])
def checks(request, monkeypatch):
    if request.param == "python":
        monkeypatch.setenv("HMCO_PYTHON_CHECKS", "1")
    elif not hmco.native_available():
        pytest.skip("hmco._core is not built")
    return request.param


@needs_exe
def test_runs_are_ragged_cell_major_and_placed_in_their_cells(precise, checks):
    ds = hmco.load(precise)
    counts = ds["cell_replicates"].values.astype(np.int64)
    assert counts.tolist() == [60, 50, 50]  # the rule's outcome for this study (seed 3)
    assert ds.sizes["run"] == counts.sum() and ds.sizes["cell"] == 3
    assert ds.attrs["replicates"] == 60 and ds.attrs["precision_max_replicates"] == 60
    assert ds.attrs["precision_metric"] == "share_within" and ds.attrs["precision_half_width"] == 0.12
    cell = ds["cell"].values.astype(np.int64)
    np.testing.assert_array_equal(np.bincount(cell, minlength=3), counts)
    np.testing.assert_array_equal(cell, np.repeat(np.arange(3), counts))
    first = np.concatenate(([0], np.cumsum(counts)))[:-1]
    np.testing.assert_array_equal(ds["replicate"].values, np.arange(ds.sizes["run"]) - first[cell])
    np.testing.assert_array_equal(ds["twist_deg_run"].values, ds["twist_deg"].values[cell])
    assert set(ds["stop_reason"].values.tolist()) <= {0, 1}


@needs_exe
def test_summary_within_share_is_the_stored_estimate(precise):
    ds = hmco.load(precise)
    s = hmco.summary(ds)
    np.testing.assert_allclose(s["within_share"].values, ds["precision_estimate"].values, rtol=0, atol=1e-12)
    half = (s["within_high"].values - s["within_low"].values) / 2
    np.testing.assert_allclose(half, ds["precision_ci_half_width"].values, rtol=0, atol=1e-12)


@needs_exe
def test_runs_that_do_not_fit_cell_replicates_are_refused(precise, checks, tmp_path):
    import h5py

    bad = tmp_path / "bad.h5"
    shutil.copy(precise, bad)
    with h5py.File(bad, "r+") as f:
        f["cell_replicates"][...] = np.array([50, 60, 50], dtype=np.int32)  # same sum, other split
    # The runs' cell and replicate are values checked when read (analysis/results/FORMAT.md §11):
    # the file opens, and reading them, or lazy=False, refuses it.
    ds = hmco.load(str(bad), verify_checksum=False)
    for read in (lambda: ds["cell"].values, lambda: ds["replicate"].values,
                 lambda: hmco.load(str(bad), verify_checksum=False, lazy=False)):
        with pytest.raises(hmco.FormatError, match=r"variable '(cell|replicate)' is \d+ at run 50, but must be its"):
            read()
    bad = tmp_path / "bad_sum.h5"  # (the Dataset above keeps its file open)
    shutil.copy(precise, bad)
    with h5py.File(bad, "r+") as f:
        f["cell_replicates"][...] = np.array([60, 50, 40], dtype=np.int32)  # not the run count
    with pytest.raises(hmco.FormatError, match=r"cell_replicates|sum"):
        hmco.load(str(bad), verify_checksum=False)
