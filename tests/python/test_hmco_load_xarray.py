"""hmco.load as an xarray user meets it: a lazy Dataset that saves (to_netcdf of it and of any
selection, then xarray.open_dataset, is identical), whose config is TOML text with a parsed view
(ds.hmco.config), that refuses a file replaced between its checks and its opening, and that
hmco.unstack turns into the study's array (sweep axes + replicate) and hmco.stack back."""
import importlib.util
import os
import shutil
import tomllib

import numpy as np
import pytest

import hmco
import hmco_testfiles
from python_study_files import EXE, needs_exe

xr = pytest.importorskip("xarray")
GOLDEN = ("joystick_fail", "joystick_tiny", "seesaw_tiny", "seesaw_duo_tiny")
ENGINES = ["h5netcdf"] + (["netcdf4"] if importlib.util.find_spec("netCDF4") else [])
THREE_AXES = """[study]
name = "three_axes"
replicates = 3
seed = 5

[scenario]
kind = "joystick"
horizon = 10

[[agents]]
name = "machine"
policy = "rotation"
sigma = 0.1
init = { theta_deg = 0.0 }

[learning]
n_min = 2
n_max = 4
max_updates = 3

[sweep]
"scenario.twist_deg" = [40.0, 120.0, 160.0]
"scenario.start" = ["fixed", "random"]
"agents.machine.sigma" = [0.1, 0.2]
"""


@pytest.fixture(scope="module")
def three_axes(tmp_path_factory):
    """A fresh 3-axis sweep (a string axis among them): 12 cells × 3 replicates."""
    if not (EXE and os.access(EXE, os.X_OK)):
        pytest.skip("HMCO_EXE (the hmco program) is not set; ctest sets it")
    d = tmp_path_factory.mktemp("three_axes")
    (d / "s.toml").write_text(THREE_AXES)
    import subprocess
    subprocess.run([EXE, "run", str(d / "s.toml"), "-o", str(d / "s.h5"), "-q"], check=True, timeout=300)
    return str(d / "s.h5")


def _saves(ds, path, engine):
    ds.to_netcdf(path, engine=engine)
    with xr.open_dataset(path, engine=engine) as back:
        back.load()
        xr.testing.assert_identical(back, ds.load())
        return back


def _attrs_are_netcdf(ds):
    for where, attrs in [("root", ds.attrs), *((n, v.attrs) for n, v in ds.variables.items())]:
        for k, v in attrs.items():
            assert isinstance(v, (str, bytes, int, float, np.number, np.ndarray)) and not isinstance(v, bool), \
                (where, k, type(v))


@pytest.mark.parametrize("name", GOLDEN)
@pytest.mark.parametrize("engine", ENGINES)
def test_a_loaded_golden_file_and_its_selections_save_and_open_identical(tmp_path, name, engine):
    ds = hmco.load(hmco_testfiles.golden(name))
    _attrs_are_netcdf(ds)
    for i, sel in enumerate((ds, ds.isel(run=slice(0, 10)), ds.isel(run=[1], update=slice(0, 3)))):
        back = _saves(sel, tmp_path / f"x{i}.nc", engine)
        assert back.hmco.config == ds.hmco.config  # the parsed view works on the saved file too


@needs_exe
def test_a_fresh_sweep_saves_and_opens_identical(tmp_path, three_axes):
    ds = hmco.load(three_axes)
    _attrs_are_netcdf(ds)
    for engine in ENGINES:
        _saves(ds.isel(run=slice(0, 10)), tmp_path / f"sub_{engine}.nc", engine)
        _saves(hmco.unstack(ds), tmp_path / f"grid_{engine}.nc", engine)


def test_the_config_is_the_files_toml_text_and_its_parsed_view(sweep_result):
    import h5py

    ds = hmco.load(sweep_result)
    with h5py.File(sweep_result, "r") as f:
        text = f.attrs["config_toml"]
    text = text.decode() if isinstance(text, bytes) else str(text)
    assert ds.attrs["config_toml"] == text and "config" not in ds.attrs
    assert ds.hmco.config == hmco.config(ds) == tomllib.loads(text)
    ds.hmco.config["study"]["name"] = "changed"  # a fresh copy each time
    assert ds.hmco.config["study"]["name"] == "joystick_tiny"
    bare = ds.copy()
    del bare.attrs["config_toml"]
    with pytest.raises(hmco.FormatError, match="no root attribute 'config_toml'"):
        bare.hmco.config


def test_a_saved_dataset_with_hostile_toml_text_is_refused_by_the_parsed_view(sweep_result):
    ds = hmco.load(sweep_result).copy()
    ds.attrs["config_toml"] = "x = " + "[" * 17 + "1" + "]" * 17
    with pytest.raises(hmco.FormatError, match="exceeds a limit"):
        ds.hmco.config


def _in_memory(ds, name):
    return ds[name].variable._in_memory  # xarray's own flag: False while the data are the file's


def test_load_is_lazy_and_lazy_false_reads_everything_and_closes(tmp_path, sweep_result):
    lazy = hmco.load(sweep_result)
    assert not _in_memory(lazy, "theta") and not _in_memory(lazy, "grad")
    np.testing.assert_array_equal(lazy["theta"].values[:, 0], 0.0)  # read on access
    copy = tmp_path / "copy.h5"
    shutil.copyfile(sweep_result, copy)
    eager = hmco.load(copy, lazy=False)
    assert all(v._in_memory for v in eager.variables.values())
    os.remove(copy)  # closed: nothing refers to the file any more
    xr.testing.assert_identical(eager, lazy.load().assign_attrs(path=str(copy)))


def test_chunks_without_dask_is_a_clear_error(small_result):
    if importlib.util.find_spec("dask") is not None:
        ds = hmco.load(small_result, chunks={"run": 4})
        assert ds["theta"].chunks is not None
        return
    with pytest.raises(ImportError, match=r"chunks.*dask is not installed \(Debian: python3-dask\)"):
        hmco.load(small_result, chunks={"run": 4})


def test_a_lazy_dataset_keeps_reading_the_file_it_checked(tmp_path, small_result, sweep_result):
    p = tmp_path / "r.h5"
    shutil.copyfile(small_result, p)
    ds = hmco.load(p)
    expected = hmco.load(small_result, lazy=False)
    shutil.copyfile(sweep_result, tmp_path / "other.h5")
    os.replace(tmp_path / "other.h5", p)  # another file under the name, after the load
    xr.testing.assert_identical(ds.load(), expected.assign_attrs(path=str(p)))


def _swap_after(monkeypatch, module, name, path, replacement, rewrite=False):
    """Runs `module.name` and then replaces (or, rewrite=True, only re-dates) the file at `path`."""
    real = getattr(module, name)

    def swapped(*args, **kwargs):
        out = real(*args, **kwargs)
        if rewrite:
            st = os.stat(path)
            os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))
        else:
            shutil.copyfile(replacement, str(path) + ".new")
            os.replace(str(path) + ".new", path)
        return out
    monkeypatch.setattr(module, name, swapped)


@pytest.mark.parametrize("rewrite", [False, True], ids=["replaced", "modified"])
@pytest.mark.parametrize("when", ["after the checksum", "after the C++ checks", "after the reader process"])
def test_a_file_changed_between_its_checks_and_its_opening_is_refused(tmp_path, monkeypatch, small_result,
                                                                      sweep_result, when, rewrite):
    from hmco import io as hio

    p = tmp_path / "r.h5"
    shutil.copyfile(small_result, p)
    if when == "after the checksum":
        _swap_after(monkeypatch, hio.file_access, "checked_identity", p, sweep_result, rewrite)
    elif when == "after the C++ checks":  # in the reader process, before h5py opens the file
        if hio.reading.native_checks() is None:
            pytest.skip("hmco._core is not built: the Python checks")
        _swap_after(monkeypatch, hio.reading, "check_natively", p, sweep_result, rewrite)
    else:
        _swap_after(monkeypatch, hio.reader_process, "run", p, sweep_result, rewrite)
    what = "modified" if rewrite else "replaced by another file"
    with pytest.raises(hmco.FormatError, match=f"r.h5: the file was {what} while it was being read"):
        hmco.load(p)


# ------------------------------------------------------------------------------------------------
# unstack / stack

@pytest.mark.parametrize("name", GOLDEN)
def test_stack_of_unstack_is_identical_on_the_golden_files(name):
    ds = hmco.load(hmco_testfiles.golden(name))
    u = hmco.unstack(ds)
    xr.testing.assert_identical(hmco.stack(u), ds.load())
    xr.testing.assert_identical(u.hmco.stack(), ds.load())
    for sel in (ds.isel(run=slice(0, 5)), ds.isel(run=[0, 3, 7])):  # entries the selection lacks: run -1
        xr.testing.assert_identical(hmco.stack(hmco.unstack(sel)), sel.load())


def test_unstack_of_a_sweep_labels_its_axes(sweep_result):
    ds = hmco.load(sweep_result)
    u = ds.hmco.unstack()
    R = int(ds.attrs["replicates"])
    assert u["theta_final"].dims == ("start", "replicate", "param")
    assert list(u["start"].values) == ["fixed", "random"] and u["start"].attrs["config_key"] == "scenario.start"
    assert u["theta"].dims == ("start", "replicate", "update", "param")
    for c, start in enumerate(ds["start"].values):
        runs = np.arange(c * R, (c + 1) * R)
        np.testing.assert_array_equal(u["theta_final"].sel(start=start).values, ds["theta_final"].values[runs])
        np.testing.assert_array_equal(u["run"].sel(start=start).values, runs)
        assert int(u["cell"].sel(start=start)) == c
        np.testing.assert_allclose(u["theta_final"].sel(start=start).mean("replicate").values,
                                   ds["theta_final"].values[runs].mean(axis=0))
    assert "start_run" not in u.variables and "run" not in u.dims


@needs_exe
def test_unstack_of_a_three_axis_sweep_is_its_grid_and_stacks_back(three_axes):
    ds = hmco.load(three_axes)
    u = hmco.unstack(ds)
    assert dict(u.sizes) == {"machine_sigma": 2, "start": 2, "twist_deg": 3, "replicate": 3,
                             "update": ds.sizes["update"], "param": 1, "agent": 1}
    assert list(u["twist_deg"].values) == [40.0, 120.0, 160.0] and list(u["start"].values) == ["fixed", "random"]
    one = u.sel(twist_deg=120, start="random", machine_sigma=0.2)
    runs = np.flatnonzero((ds["twist_deg_run"].values == 120) & (ds["start_run"].values == "random")
                          & (ds["machine_sigma_run"].values == 0.2))
    np.testing.assert_array_equal(one["run"].values, runs)
    np.testing.assert_array_equal(one["theta_final"].values, ds["theta_final"].values[runs])
    assert u["theta_final"].sel(twist_deg=120).mean("replicate").dims == ("machine_sigma", "start", "param")
    xr.testing.assert_identical(hmco.stack(u), ds.load())
    sub = ds.isel(run=slice(4, 20))
    xr.testing.assert_identical(hmco.stack(hmco.unstack(sub)), sub.load())


def test_a_design_unstacks_to_cells_with_its_factors_on_them(sweep_result):
    # A design's points are no grid (DESIGN contract): root attribute design_method and per-cell
    # design_point; the factors are cell variables like sweep axes.
    ds = hmco.load(sweep_result, lazy=False)
    ds = ds.assign_attrs(design_method="sobol", design_factors="start")
    ds["design_point"] = ("cell", np.arange(ds.sizes["cell"], dtype=np.int32))
    u = hmco.unstack(ds)
    assert u["theta_final"].dims == ("cell", "replicate", "param")
    assert "start" in u.coords and u["start"].dims == u["design_point"].dims == ("cell",)
    np.testing.assert_array_equal(u["cell"].values, np.arange(ds.sizes["cell"]))
    xr.testing.assert_identical(hmco.stack(u), ds)


def test_cells_that_repeat_a_value_are_no_grid_and_keep_the_cell_dim(sweep_result):
    ds = hmco.load(sweep_result, lazy=False)
    same = np.array(["fixed", "fixed"], dtype=object)
    ds = ds.assign_coords(start=("cell", same, ds["start"].attrs),
                          start_run=("run", same[ds["cell"].values], ds["start_run"].attrs))
    u = hmco.unstack(ds)
    assert "cell" in u.dims and "start" in u.coords
    xr.testing.assert_identical(hmco.stack(u), ds)
