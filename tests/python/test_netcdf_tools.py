"""Any NetCDF tool reads hmco's files: `ncdump -h` (Debian's netcdf-bin) and xarray's `netcdf4` engine
(python3-netcdf4, the netCDF-C library) open every kind of file hmco writes — a joystick sweep, a
seesaw with an adapting human (its extra variables), a task that changes, two shards and their merge
(every file carries the whole-file checksum attribute) — and the netcdf4 engine sees the same
variables, dimensions and values as h5netcdf (the engine hmco.load uses). The golden files too.

Input: HMCO_EXE (set by ctest); the tests that run hmco skip without it. The tools are installed by
.ci/setup; a machine without them skips with the package to install."""
import os
import shutil
import subprocess

import numpy as np
import pytest

xr = pytest.importorskip("xarray")

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
EXE = os.environ.get("HMCO_EXE")
needs_exe = pytest.mark.skipif(not EXE, reason="HMCO_EXE not set (run through ctest)")
NCDUMP = shutil.which("ncdump")
needs_ncdump = pytest.mark.skipif(not NCDUMP, reason="ncdump not found (Debian package netcdf-bin)")
try:
    import netCDF4  # noqa: F401
    HAVE_NETCDF4 = True
except ImportError:
    HAVE_NETCDF4 = False
needs_netcdf4 = pytest.mark.skipif(not HAVE_NETCDF4, reason="netCDF4 not importable (Debian package python3-netcdf4)")

JOYSTICK = os.path.join(REPO, "data", "golden", "joystick_tiny.toml")
GOLDEN = sorted(os.path.join(REPO, "data", "golden", f) for f in os.listdir(os.path.join(REPO, "data", "golden"))
                if f.endswith(".h5"))


def _hmco(*args):
    done = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, f"hmco {' '.join(args)}: exit {done.returncode}\n{done.stderr}"


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """{kind: path} of freshly written files of every kind."""
    if not EXE:
        pytest.skip("HMCO_EXE not set (run through ctest)")
    d = tmp_path_factory.mktemp("nc")
    out = {}
    out["sweep"] = str(d / "sweep.h5")
    _hmco("run", JOYSTICK, "-o", out["sweep"], "-q", "--set", 'sweep."scenario.twist_deg"=[10, 50]')
    out["human"] = str(d / "human.h5")
    _hmco("run", os.path.join(REPO, "studies", "beyond", "seesaw_slacking.toml"), "-o", out["human"], "-q",
          "--set", "study.replicates=2", "--set", "learning.max_updates=4")
    out["change"] = str(d / "change.h5")
    _hmco("run", JOYSTICK, "-o", out["change"], "-q", "--set", "scenario.twist_change_deg=40",
          "--set", "scenario.twist_change_update=1")
    shards = [str(d / f"part{i}.h5") for i in range(2)]
    for i, s in enumerate(shards):
        _hmco("run", JOYSTICK, "-o", s, "-q", "--shard", f"{i}/2")
    out["shard"] = shards[0]
    out["merged"] = str(d / "merged.h5")
    _hmco("merge", "-o", out["merged"], *shards)
    return out


KINDS = ["sweep", "human", "change", "shard", "merged"]


def _ncdump_header(path):
    done = subprocess.run([NCDUMP, "-h", path], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, f"ncdump -h {path}: exit {done.returncode}\n{done.stderr}"
    return done.stdout


def _assert_header(text, ds):
    assert "dimensions:" in text and "variables:" in text
    for dim, size in ds.sizes.items():
        assert f"\t{dim} = {size} ;" in text or f"\t{dim} = UNLIMITED ; // ({size} currently)" in text, dim
    assert "theta(run, update, param)" in text
    assert f":hmco_schema_version = {int(ds.attrs['hmco_schema_version'])}" in text  # 3, or 2 for the golden files


def _assert_checksummed(path):
    """The file carries hmco's 512-byte user block with the whole-file checksum (FORMAT.md §7)."""
    import h5py

    with h5py.File(path, "r") as f:
        assert f.userblock_size == 512, path


def _assert_same(path):
    with xr.open_dataset(path, engine="h5netcdf") as a, xr.open_dataset(path, engine="netcdf4") as b:
        a, b = a.load(), b.load()
        assert dict(a.sizes) == dict(b.sizes)
        assert set(a.variables) == set(b.variables)
        for name in a.variables:
            x, y = a[name].values, b[name].values
            assert x.shape == y.shape and a[name].dims == b[name].dims, name
            if x.dtype.kind == "f":
                assert np.array_equal(x, y, equal_nan=True), name
            else:
                assert (x == y).all(), name
    return a


@needs_exe
@needs_ncdump
@pytest.mark.parametrize("kind", KINDS)
def test_ncdump_reads_the_header(files, kind):
    _assert_checksummed(files[kind])
    with xr.open_dataset(files[kind], engine="h5netcdf") as ds:
        _assert_header(_ncdump_header(files[kind]), ds)


@needs_exe
@needs_netcdf4
@pytest.mark.parametrize("kind", KINDS)
def test_netcdf4_engine_sees_what_h5netcdf_sees(files, kind):
    ds = _assert_same(files[kind])
    if kind == "human":
        assert "human_kp" in ds.variables and ds["human_kp"].dims == ("run", "update")


@needs_ncdump
@needs_netcdf4
@pytest.mark.parametrize("path", GOLDEN, ids=os.path.basename)
def test_golden_files_open_with_both_tools(path):
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        _assert_header(_ncdump_header(path), ds)
    _assert_same(path)
