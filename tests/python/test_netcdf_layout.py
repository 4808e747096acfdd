"""The result file's NetCDF-4 view (xarray + h5netcdf) and its raw HDF5 attributes (h5py).

Input: HMCO_SAMPLE_RESULTS, the file `write_sample_results` makes from the sample study of
tests/analysis/sample_results.hpp (values are closed formulas of run/update/param given there), and
HMCO_SAMPLE_RESULTS_OTHER, the same study written with another thread count and arrival order.
"""
import os

import numpy as np
import pytest

h5py = pytest.importorskip("h5py")
xr = pytest.importorskip("xarray")

SAMPLE = os.environ.get("HMCO_SAMPLE_RESULTS")
OTHER = os.environ.get("HMCO_SAMPLE_RESULTS_OTHER")
pytestmark = pytest.mark.skipif(not SAMPLE, reason="HMCO_SAMPLE_RESULTS not set (run through ctest)")

RUNS, UPDATES, PARAMS, CELLS, AGENTS, EPISODES = 12, 5, 3, 4, 2, 8


def rows(run):
    return 1 + run % 5


@pytest.fixture(scope="module")
def ds():
    with xr.open_dataset(SAMPLE, engine="h5netcdf") as d:
        yield d.load()


def test_named_dimensions(ds):
    assert dict(ds.sizes) == {"run": RUNS, "update": UPDATES, "param": PARAMS, "cell": CELLS,
                              "agent": AGENTS, "episode": EPISODES}


def test_variable_dimensions(ds):
    assert ds.theta.dims == ("run", "update", "param")
    assert ds.grad.dims == ("run", "update", "param")
    assert ds.theta_final.dims == ("run", "param")
    assert ds.return_mean.dims == ("run", "update")
    assert ds.n_loop_episodes.dims == ("run", "update")
    assert ds.sigma.dims == ("run", "update", "agent")
    assert ds.zeta.dims == ("run", "update")
    assert ds.episode_return.dims == ("run", "episode")
    for name in ("status", "cell", "replicate", "n_updates", "n_episodes", "n_steps", "n_skipped_loops"):
        assert ds[name].dims == ("run",), name
    assert ds.twist_deg.dims == ("cell",)
    assert ds.param_name.dims == ("param",)
    assert ds.agent_name.dims == ("agent",)


def test_per_run_values(ds):
    runs = np.arange(RUNS)
    np.testing.assert_array_equal(ds.cell.values, runs // 3)
    np.testing.assert_array_equal(ds.replicate.values, runs % 3)
    assert ds.status.dtype == np.int8
    expected_status = np.where(runs == 7, 3, runs % 3)
    np.testing.assert_array_equal(ds.status.values, expected_status)
    np.testing.assert_array_equal(ds.n_updates.values, [rows(r) - 1 for r in runs])
    np.testing.assert_array_equal(ds.n_steps.values, [100 * (rows(r) - 1) for r in runs])


def test_status_flags(ds):
    np.testing.assert_array_equal(ds.status.attrs["flag_values"], [-1, 0, 1, 2, 3])
    assert ds.status.attrs["flag_meanings"] == "pending converged max_updates budget diverged"


def test_traces_and_nan_padding(ds):
    theta = ds.theta.values
    for r in range(RUNS):
        for u in range(UPDATES):
            for p in range(PARAMS):
                if u < rows(r):
                    assert theta[r, u, p] == 100 * r + 10 * u + p + 0.5
                else:
                    assert np.isnan(theta[r, u, p])
        assert np.isnan(ds.grad.values[r, 0]).all()
        assert np.isnan(ds.return_mean.values[r, rows(r):]).all()
        assert np.isfinite(ds.sigma.values[r, :rows(r)]).all()
        assert np.isnan(ds.sigma.values[r, rows(r):]).all()
        np.testing.assert_array_equal(ds.theta_final.values[r], theta[r, rows(r) - 1])
    # n_loop_episodes carries _FillValue = -1, so xarray masks the padding to NaN.
    assert ds.n_loop_episodes.values[0, 0] == 0
    assert np.isnan(ds.n_loop_episodes.values[0, 1:]).all()
    # Cell 3 (runs 9-11) records no episodes.
    assert np.isnan(ds.episode_return.values[9:]).all()
    assert ds.episode_return.values[4, 7] == 4 + 0.5 * 7 + 0.125


def test_axis_coordinates(ds):
    np.testing.assert_array_equal(ds.twist_deg.values, [10.0, 10.0, 50.0, 50.0])
    assert list(ds.start.values) == ["fixed", "random", "fixed", "random"]
    assert ds.twist_deg.attrs["config_key"] == "scenario.twist_deg"
    assert ds.start.attrs["config_key"] == "scenario.start"
    # A run's axis value is one indexing step away.
    np.testing.assert_array_equal(ds.twist_deg.values[ds.cell.values], np.repeat([10.0, 10.0, 50.0, 50.0], 3))


def test_names_and_units(ds):
    assert list(ds.param_name.values) == ["machine.theta", "machine.w1", "human.kd"]
    assert list(ds.param_units.values) == ["rad", "1", "N m s/rad"]
    assert list(ds.agent_name.values) == ["machine", "human"]
    assert "param_units" in ds.theta.attrs["units"] and "rad" in ds.theta.attrs["units"]


def test_root_attributes_h5py():
    with h5py.File(SAMPLE, "r") as f:
        a = f.attrs
        assert a["hmco_schema_version"] == 3  # analysis/results/FORMAT.md
        assert a["Conventions"] == "CF-1.8"
        assert a["study_name"] == "sample"
        assert a["seed"] == 42
        assert a["streams"] == "paired"
        assert a["cells_correlated"] == 1
        assert a["rng"] == "Philox4x32-10"
        assert a["replicates"] == 3
        assert a["threads"] == 2
        assert a["lanes"] == 16
        assert a["wall_seconds"] == 1.5
        assert a["env_steps"] == 12345
        assert a["config_toml"].startswith("[study]")
        assert a["sweep_axes"] == "twist_deg start"
        assert len(a["created_utc"]) == 20
        assert "_nc4_non_coord_cell" in f and f["cell"].shape == (CELLS,)


def test_hmco_load_checks_the_writer_output():
    """The C++ writer's file passes every check of hmco.load (checksum block, schema, values) but the
    last: the sample study is built in code (sample_results.hpp: a parameter layout and per-cell
    episode recording no config can give), and its stored config_toml is a stub, so load refuses it
    as a file its config does not describe."""
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "analysis", "python"))
    import hmco
    from hmco import io as hio

    with open(SAMPLE, "rb") as f:
        assert f.read(12) == b"HMCO-RESULT\n"
    hio.check_file_checksum(SAMPLE)
    with h5py.File(SAMPLE, "r") as f:  # the writer's own output: read here, in this process
        config, lengths, axes, replicates = hio._Checker(SAMPLE, f).check()
    assert lengths == {"run": RUNS, "update": UPDATES, "param": PARAMS, "cell": CELLS, "agent": AGENTS,
                       "episode": EPISODES}
    assert axes == ["twist_deg", "start"] and replicates == 3 and config["study"]["name"] == "sample"
    # The Python checks (HMCO_PYTHON_CHECKS=1) and the C++ ones (with hmco._core) both refuse it.
    messages = {"1": "root attribute 'config_toml' lacks 'scenario.kind'", "0": "scenario.kind is required"}
    for python, message in messages.items():
        os.environ["HMCO_PYTHON_CHECKS"] = python
        try:
            if python == "0" and hmco.reading.native_checks() is None:
                continue
            with pytest.raises(hmco.FormatError, match=message):
                hmco.load(SAMPLE)
        finally:
            del os.environ["HMCO_PYTHON_CHECKS"]


@pytest.mark.skipif(not OTHER, reason="HMCO_SAMPLE_RESULTS_OTHER not set")
def test_datasets_identical_for_other_threads_and_order():
    with h5py.File(SAMPLE, "r") as a, h5py.File(OTHER, "r") as b:
        assert a.attrs["threads"] != b.attrs["threads"]
        assert sorted(a.keys()) == sorted(b.keys())
        for name in a:
            x, y = a[name][()], b[name][()]
            if x.dtype.kind == "f":
                np.testing.assert_array_equal(x, y, err_msg=name)  # NaN == NaN here
            else:
                assert (x == y).all(), name
            skip = {"DIMENSION_LIST", "REFERENCE_LIST"}  # object references, compared by h5diff
            assert {k: str(v) for k, v in a[name].attrs.items() if k not in skip} == \
                   {k: str(v) for k, v in b[name].attrs.items() if k not in skip}, name
