"""hmco.load on the golden files of data/golden (made by hmco from data/golden/*.toml) and on hostile files
(more of them: test_hmco_load_hostile.py)."""
import math
import os
import sys

import numpy as np
import pytest

h5py = pytest.importorskip("h5py")
pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "analysis", "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hmco  # noqa: E402
import hmco_testfiles  # noqa: E402

GOLDEN = os.path.join(REPO, "data", "golden")
JOY = os.path.join(GOLDEN, "joystick_tiny.h5")
FAIL = os.path.join(GOLDEN, "joystick_fail.h5")
SEESAW = os.path.join(GOLDEN, "seesaw_tiny.h5")
DUO = os.path.join(GOLDEN, "seesaw_duo_tiny.h5")


@pytest.fixture(scope="module")
def joy():
    return hmco.load(JOY)


@pytest.fixture(scope="module")
def seesaw():
    return hmco.load(SEESAW)


def test_golden_files_are_small():
    for f in (JOY, FAIL, SEESAW, DUO):
        assert os.path.getsize(f) < 300_000, f


def test_dimensions_coordinates_and_dtypes(joy):
    assert joy.sizes["run"] == 16 and joy.sizes["cell"] == 2 and joy.sizes["param"] == 1
    assert joy.sizes["update"] == 41  # max_updates = 40, row 0 = initial policy
    assert "start" in joy.coords and joy["start"].dims == ("cell",)
    assert list(joy["start"].values) == ["fixed", "random"]
    assert joy["start_run"].dims == ("run",)
    np.testing.assert_array_equal(joy["start_run"].values, joy["start"].values[joy["cell"].values])
    assert "param_name" in joy.coords and list(joy["param_name"].values) == ["machine.theta"]
    assert joy["status"].dtype == np.int8
    assert joy["theta"].dtype == np.float64 and joy["theta"].dims == ("run", "update", "param")
    assert joy["cell"].dtype == np.int32
    assert set(joy["status_label"].values) <= {"pending", "converged", "max_updates", "budget", "diverged"}
    cat = hmco.status_categorical(joy)
    assert list(cat.categories) == ["pending", "converged", "max_updates", "budget", "diverged"]
    np.testing.assert_array_equal(np.asarray(cat.astype(str)), joy["status_label"].values.astype(str))


def test_config_parsed(joy):
    cfg = joy.hmco.config
    assert cfg["study"]["name"] == "joystick_tiny"
    assert cfg["scenario"]["twist_deg"] == 10
    assert cfg["learning"]["max_updates"] == 40
    np.testing.assert_array_equal(hmco.per_run(joy, "scenario.twist_deg"), np.full(16, 10.0))
    np.testing.assert_array_equal(hmco.per_run(joy, "scenario.start"), joy["start_run"].values)


def test_sweep_axis_from_agent_key(seesaw):
    assert "machine_sigma" in seesaw.coords
    assert seesaw["machine_sigma"].attrs["config_key"] == "agents.machine.sigma"
    per_run = hmco.per_run(seesaw, "agents.machine.sigma")
    np.testing.assert_array_equal(per_run, seesaw["machine_sigma_run"].values)
    # The exploration variance recorded at update 0 is the swept Σ.
    np.testing.assert_array_equal(seesaw["sigma"].values[:, 0, 0], per_run)


def test_nan_padding_after_termination():
    ds = hmco.load(FAIL)  # every run converges after a few updates
    n = ds["n_updates"].values
    assert (n < ds.sizes["update"] - 1).all()
    for r in range(ds.sizes["run"]):
        assert np.isfinite(ds["theta"].values[r, : n[r] + 1]).all()
        assert np.isnan(ds["theta"].values[r, n[r] + 1:]).all()
        assert np.isnan(ds["return_mean"].values[r, n[r] + 1:]).all()
        assert np.isnan(ds["n_loop_episodes"].values[r, n[r] + 1:]).all()
        assert np.isnan(ds["grad"].values[r, 0]).all()
        np.testing.assert_array_equal(ds["theta_final"].values[r], ds["theta"].values[r, n[r]])


def test_no_sweep_file_has_one_cell():
    ds = hmco.load(FAIL)
    assert hmco.sweep_axes(ds) == [] and hmco.n_cells(ds) == 1


# --- hostile files ------------------------------------------------------------------------------

def _expect(path, *fragments):
    with pytest.raises(hmco.FormatError) as e:
        hmco.load(path)
    msg = str(e.value)
    assert str(path) in msg
    for f in fragments:
        assert f in msg, msg
    assert isinstance(e.value, ValueError)


def test_missing_file(tmp_path):
    _expect(tmp_path / "nope.h5", "no such file")


def test_not_hdf5(tmp_path):
    p = tmp_path / "text.h5"
    p.write_text("hello, not HDF5\n" * 100)
    _expect(p, "not an HDF5 file")


def test_truncated_golden(tmp_path):
    p = tmp_path / "truncated.h5"
    data = open(JOY, "rb").read()
    p.write_bytes(data[: len(data) // 2])
    _expect(p, "truncated or appended to")


def test_foreign_hdf5(tmp_path):
    p = tmp_path / "foreign.h5"
    with h5py.File(p, "w") as f:
        f["x"] = np.arange(3)
        f.attrs["creator"] = "someone else"
    _expect(p, "not an hmco result file of schema 2")
    with pytest.raises(hmco.FormatError, match="hmco_schema_version"):
        hmco.load(p, verify_checksum=False)


@pytest.mark.usefixtures("python_checks")  # the Python checks' message
def test_other_schema_version(tmp_path):
    def v4(f):
        f.attrs["hmco_schema_version"] = np.int32(4)
    _expect(hmco_testfiles.variant(JOY, tmp_path / "v4.h5", v4), "schema version 4", "supports versions 2 to 3")


@pytest.mark.usefixtures("python_checks")  # the Python checks' message
def test_theta_deleted(tmp_path):
    def drop(f):
        del f["theta"]
    _expect(hmco_testfiles.variant(JOY, tmp_path / "no_theta.h5", drop), "lacks required variable", "theta")
